"""The team's NMPC (placeholder until the NMPC issue lands)."""


def nmpc_problem(spec, models):
    return None
