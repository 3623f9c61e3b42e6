// actions_io.cpp — being written.
