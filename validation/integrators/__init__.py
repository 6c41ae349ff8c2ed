"""Chapter ``integrators``: the stability sweep's numpy reference and OpenCL runner
(:mod:`.sweep`), its command line (:mod:`.cli`, ``python -m validation integrators``) and its
tests (OpenCL vs numpy, analytic energy bounds and convergence orders)."""
