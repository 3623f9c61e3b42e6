// kinematics.cpp — being written.
