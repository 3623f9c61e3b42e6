// file_io.cpp — being written.
