// rotation.cpp — being written.
