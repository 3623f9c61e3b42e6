// Baum–Welch timed apart from reading its input: what hmmlearn_compare.py runs beside hmmlearn.
//   fit_hmm_timed DATA.json INIT.hmm.json ITERATIONS [THREADS]
// reads the fit-hmm data and the smd-hmm/1 model (as `smd-laban fit-hmm DATA --init INIT`), then
// runs fit from exactly those parameters for ITERATIONS iterations (every one: negative tolerance)
// with THREADS E-step threads (default 0: every hardware thread), and prints one JSON object: the
// reading time, the fit's time, the time of each iteration (E-step and M-step, from one E-step's end
// to the next's; the first from the fit's start), the log-likelihood history and the fitted means and variances.
#include <smd/laban/hmm.hpp>
#include <smd/laban/hmm_io.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

void print_array(const char* name, const std::vector<double>& v, bool last = false) {
    std::printf("\"%s\": [", name);
    for (std::size_t k = 0; k < v.size(); ++k)
        std::printf("%s%.17g", k > 0 ? ", " : "", v[k]);
    std::printf("]%s\n", last ? "" : ",");
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 4 || argc > 5) {
        std::fprintf(stderr, "usage: fit_hmm_timed DATA.json INIT.hmm.json ITERATIONS [THREADS]\n");
        return 2;
    }
    try {
        const Clock::time_point t0 = Clock::now();
        const std::vector<smd::laban::Sequence> data = smd::laban::read_sequences(argv[1]);
        const smd::laban::GaussianHmm init = smd::laban::read_hmm(argv[2]);
        const Clock::time_point t1 = Clock::now();

        smd::laban::FitParams params;
        params.max_iterations = std::stoul(argv[3]);
        params.tolerance = -1.0;
        params.threads = argc == 5 ? std::stoul(argv[4]) : 0;
        std::vector<Clock::time_point> marks;
        marks.reserve(params.max_iterations + 1);
        params.progress = [&marks](std::size_t, double) { marks.push_back(Clock::now()); };
        const smd::laban::FitResult result = smd::laban::fit(init, data, params);
        const Clock::time_point t2 = Clock::now();

        // Entry 0: the fit's checks and first E-step; entry k: the M-step of update k and the E-step
        // after it.
        std::vector<double> iteration_ms;
        iteration_ms.reserve(marks.size());
        for (std::size_t k = 0; k < marks.size(); ++k)
            iteration_ms.push_back(ms(marks[k] - (k == 0 ? t1 : marks[k - 1])));
        std::printf("{\"read_ms\": %.6g, \"fit_ms\": %.6g, \"threads\": %zu,\n", ms(t1 - t0), ms(t2 - t1),
                    params.threads);
        print_array("iteration_ms", iteration_ms);
        print_array("log_likelihood_history", result.log_likelihood_history);
        print_array("means", result.model.means);
        print_array("vars", result.model.vars, true);
        std::printf("}\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fit_hmm_timed: %s\n", e.what());
        return 1;
    }
    return 0;
}
