# The robot model library (mra_pr2arm_model); see arm_model.hpp.
