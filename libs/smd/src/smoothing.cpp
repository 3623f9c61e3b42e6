// smoothing.cpp — being written.
