// smd-laban fit-hmm: one Gaussian HMM trained by Baum–Welch on a sequence file (smd-hmm/1 out), from
// an equal-length segmentation or from a model given with --init.
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/hmm.hpp>
#include <smd/laban/hmm_io.hpp>

#include <iostream>
#include <memory>
#include <optional>

namespace smd::laban_tool {

namespace {

using namespace smd::laban;

struct FitOptions {
    std::string data, init, output;
    std::optional<std::size_t> states, iterations;
    std::optional<std::string> topology, covariance;
    double tolerance = 1e-4, min_var = 1e-6;
    bool quiet = false;
};

int fit_hmm(const FitOptions& o) {
    if (!o.iterations) return usage("fit-hmm needs --iterations");
    if (o.init.empty() && (!o.states || !o.topology))
        return usage("fit-hmm needs --states and --topology, or --init MODEL.json");
    const std::vector<Sequence> data = read_sequences(o.data);
    const std::string data_name = smd::display_name(o.data);
    GaussianHmm model;
    if (!o.init.empty()) {
        model = read_hmm(o.init);
        const std::string init_name = smd::display_name(o.init);
        const char* topology = topology_of(model) == Topology::left_right ? "left-right" : "ergodic";
        const char* covariance = model.covariance == Covariance::diag ? "diag" : "full";
        if (o.states && *o.states != model.states)
            return usage("--states " + std::to_string(*o.states) + " disagrees with " + init_name + ", which has " +
                         std::to_string(model.states) + " states; omit --states with --init");
        if (o.topology && *o.topology != topology)
            return usage("--topology " + *o.topology + " disagrees with " + init_name + ", whose transitions are " +
                         topology + "; omit --topology with --init");
        if (o.covariance && *o.covariance != covariance)
            return usage("--covariance " + *o.covariance + " disagrees with " + init_name + ", whose covariances are " +
                         covariance + "; omit --covariance with --init");
    } else {
        const HmmParams params{o.covariance == "full" ? Covariance::full : Covariance::diag, o.min_var};
        const Topology topology = *o.topology == "ergodic" ? Topology::ergodic : Topology::left_right;
        model = smd::tools::within_file(data_name, [&] { return initialize(data, *o.states, topology, params); });
    }
    const bool progress = smd::tools::progress_wanted(o.quiet);
    FitParams params;
    params.max_iterations = *o.iterations;
    params.tolerance = o.tolerance;
    params.min_var = o.min_var;
    if (progress)
        params.progress = [&](std::size_t k, double ll) {
            std::cerr << "\rsmd-laban: iteration " << k << " of " << *o.iterations << ", log-likelihood " << ll << "   "
                      << std::flush;
        };
    const FitResult result = smd::tools::within_file(data_name, [&] { return fit(model, data, params); });
    if (progress) std::cerr << (result.converged ? "\nsmd-laban: converged\n" : "\n");
    write_hmm(result.model, o.output, result.log_likelihood_history);
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_fit_hmm(CLI::App& app) {
    auto o = std::make_shared<FitOptions>();
    CLI::App* cmd = app.add_subcommand("fit-hmm", "train one Gaussian HMM by Baum–Welch (smd-hmm/1 out)");
    cmd->add_option("DATA", o->data, "sequences: {\"sequences\": [[[f1..fD], ...], ...]}; - reads stdin")->required();
    cmd->add_option("--init", o->init, "smd-hmm/1 model to start from (default: equal-length segmentation)");
    cmd->add_option("--states", o->states, "number of states")->check(CLI::Range(1, 1000));
    cmd->add_option("--topology", o->topology, "transitions")->check(CLI::IsMember({"left-right", "ergodic"}));
    cmd->add_option("--covariance", o->covariance, "emission covariances (default diag)")
        ->check(CLI::IsMember({"diag", "full"}));
    cmd->add_option("--iterations", o->iterations, "at most K Baum–Welch iterations (0: the initial model)");
    cmd->add_option("--tol", o->tolerance, "stop when the log-likelihood gains less; negative runs all K")
        ->capture_default_str();
    cmd->add_option("--min-var", o->min_var, "variance floor")->capture_default_str()->check(CLI::PositiveNumber);
    cmd->add_option("-o,--output", o->output, "model to write (with its log_likelihood_history); - is stdout")
        ->required();
    cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
    return {cmd, [o] { return fit_hmm(*o); }};
}

} // namespace smd::laban_tool
