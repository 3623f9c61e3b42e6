// moving_frame.cpp — being written.
