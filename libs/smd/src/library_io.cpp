// library_io.cpp — being written.
