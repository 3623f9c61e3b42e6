// arc_length.cpp — being written.
