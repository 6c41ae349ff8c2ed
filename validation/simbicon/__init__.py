"""Chapter ``simbicon``: the independent numpy oracle of the SIMBICON walker. :mod:`.biped` is
the paper's planar 7-link biped rebuilt from the constants ``pantin simbicon dynamics`` prints
(forward kinematics, and the Lagrangian M(q) q̈ + C(q, q̇) q̇ + G(q) = τ with ∂M/∂q by the
complex step); :mod:`.controller` is the SIMBICON law written from the paper (FSM rows of
Table 1, PD with balance feedback θd = θd0 + cd·d + cv·v on the swing hip, torso and swing hip
in the world frame, the stance hip's τ = −τ_torso − τ_swing, the torque limit) and the chapter's
ablations. The tests check the CLI's ABA accelerations and kinematics at random states, and the
torques, read-outs, FSM transitions, contact flags and flight steps of walks traced by
``pantin simbicon trace``."""
