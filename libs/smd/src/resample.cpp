// resample.cpp — being written.
