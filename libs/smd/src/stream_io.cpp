// stream_io.cpp — being written.
