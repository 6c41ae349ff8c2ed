"""Chapter ``shallow_water``: scenario files, the numpy reference and the OpenCL runner
(:mod:`.water`), the committed scenarios and goldens (:mod:`.scenarios`, data in
``validation/shallow_water/scenarios/``), the command line (:mod:`.cli`, ``python -m validation
shallow_water``) and the oracle-side benchmark (``python -m validation.shallow_water.bench``)."""
