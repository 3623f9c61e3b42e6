// take_io.cpp — being written.
