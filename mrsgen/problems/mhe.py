"""The MHE of one observed robot (placeholder until the MHE issue lands)."""


def mhe_problem(spec, model):
    return None
