# The pr2arm domain and plugin; see ../model/arm_model.hpp for what it uses of the robot.
