"""Reference solvers off the pipeline: CasADi+IPOPT on the very NLPs the generated solvers
solve (the NMPC's and the MHE's), for tests and benchmarks."""
