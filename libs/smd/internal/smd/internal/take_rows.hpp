#pragma once
// The take reader's two-thread row reading (take_io.cpp, docs/reading.md "Speed"), observed: how
// many rows the second thread read that the reader took, since the program started. For tests
// and benchmarks that must know the parallel path ran, not merely that the result was right.

#include <cstdint>

namespace smd::internal {

std::uint64_t rows_read_ahead() noexcept;

} // namespace smd::internal
