"""Contact-law families. Each family is one module with a ``none`` variant where it makes sense; the
law codes below are passed to the kernels as Numba *literals*, so the law is fixed when the step
function is compiled and no law test remains in the hot loop."""

NORMAL_LAWS = {"hertz": 0, "linear": 1}
TANGENTIAL_LAWS = {"mindlin": 0, "linear_history": 1, "none": 2}
ROLLING_LAWS = {"cdt": 0, "none": 1}
