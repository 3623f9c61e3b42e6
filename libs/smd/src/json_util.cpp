// json_util.cpp — being written.
