// validate.cpp — being written.
