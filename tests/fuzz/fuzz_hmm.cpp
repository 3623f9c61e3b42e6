// libFuzzer target for the smd-hmm readers (hmm_io.hpp): the input is read as a model and as a
// file of sequences; each returns or throws smd::Error.
#include <smd/error.hpp>
#include <smd/laban/hmm_io.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::laban::parse_hmm(text, "fuzz");
    } catch (const smd::Error&) {
    }
    try {
        (void)smd::laban::parse_sequences(text, "fuzz");
    } catch (const smd::Error&) {
    }
    return 0;
}
