// units.cpp — being written.
