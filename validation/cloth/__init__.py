"""Chapter ``cloth``: the independent numpy reference (:mod:`.reference`: spring forces, one
PBD step, one XPBD step) and its tests against the native CLI (``pantin cloth step``)."""
