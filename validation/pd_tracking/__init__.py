"""Chapter ``pd_tracking``: an independent numpy reference (:mod:`.reference`) of the per-joint
gains, inertias, torque limits and explicit-PD dt limits the chapter's panel shows, and of one PD
joint's step response (a free two-body knee, reduced to one degree of freedom), and its tests
against the native CLI (``pantin pd_tracking track``, ``pantin ragdoll describe``)."""
