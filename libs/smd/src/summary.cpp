// summary.cpp — being written.
