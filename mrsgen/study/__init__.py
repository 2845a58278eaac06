"""Stage 6: what users look at: figures of merit and plots of a run, the main simulate job, the
MHE-vs-EKF Monte-Carlo study, the timing benchmarks against CasADi+IPOPT."""
