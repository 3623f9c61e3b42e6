// smd-recognize: a take (or capture stream) in, the actions it shows out (smd-actions/1).
// Thesis §4.2; `calibrate` measures a user's profile from three minimal gestures (§4.2.2).
#include "recognition_support.hpp"
#include "neutral_actions.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/model.hpp>
#include <smd/recognition/calibration.hpp>
#include <smd/recognition/recognize.hpp>

#include <cmath>
#include <iostream>
#include <optional>

int main(int argc, char** argv) {
    CLI::App app{"Recognize the actions of each track of a take (smd-take/1 or smd-stream/1) and write\n"
                 "them as an action list (smd-actions/1). Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-recognize"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string take_path, library_path, profile_path, laban_path, output = "-";
    bool tokens = false, smooth = false, no_templates = false, relative_efforts = false;
    smd::recognition::RecognizeOptions options;
    app.add_option("TAKE", take_path, "take or stream to recognize; - reads standard input");
    app.add_option("-l,--library", library_path, "action library (default: the bundled default library)");
    app.add_option("-p,--profile", profile_path, "calibration profile (smd-profile/1) from 'calibrate'");
    app.add_option("-o,--output", output, "action list to write; - is standard output")->capture_default_str();
    app.add_option("--laban", laban_path,
                   "also classify each segment's Laban Effort with this model (smd-laban/1); "
                   "'default' is the bundled data/laban/default.laban.json; 'none' classifies nothing (as "
                   "without --laban)");
    app.add_flag("--tokens", tokens, "also write each track's token stream");
    app.add_flag("--relative-efforts", relative_efforts,
                 "with --laban: read each segment's Effort relative to its action performed neutrally "
                 "(synthesized from the library's pattern over the segment's duration) rather than by the "
                 "model alone");
    app.add_flag("--smooth", smooth, "Laplacian-smooth positions before tokenizing");
    std::string mode = "global";
    app.add_option("--matcher", mode,
                   "global: the whole token stream parsed at once (weighted edits); greedy: the thesis's "
                   "Algorithm 1 (longest exact match first)")
        ->capture_default_str()
        ->check(CLI::IsMember({"global", "greedy"}));
    app.add_option("--velocity-window", options.segmenter.velocity_window_seconds,
                   "seconds over which token velocities are measured (0: per sample, as the thesis)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, smd::recognition::kMaxVelocityWindow));
    app.add_option("--max-distance", options.matcher.max_distance,
                   "greedy matcher: edit distance allowed for approximate matches")
        ->capture_default_str()
        ->check(CLI::Range(0, 8));
    app.add_flag("--no-templates", no_templates,
                 "read learned actions by their patterns alone, without comparing segments with the "
                 "examples' paths they keep");
    app.add_option("--rho", options.segmenter.rho, "translation/rotation ratio, m per rad")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--radius", options.context.default_radius,
                   "interactions: the characters' bounding-sphere radius, m, for Hall's distance zones "
                   "(default: the bundled mannequin's; smd-transfer uses each track's character's)")
        ->capture_default_str()
        ->check(CLI::Range(0.01, 100.0));

    std::string translation, rotation, slow, track_id, user;
    CLI::App* calibrate = app.add_subcommand("calibrate", "measure a user's profile from three minimal gestures");
    calibrate->add_option("--translation", translation, "take of a minimal translation-only gesture")->required();
    calibrate->add_option("--rotation", rotation, "take of a minimal rotation-only gesture")->required();
    calibrate->add_option("--slow", slow, "take of a gesture at the slowest intended speed")->required();
    calibrate->add_option("--track", track_id, "track to use in each take (default: the only one)");
    calibrate->add_option("--user", user, "name stored in the profile");
    calibrate->add_option("-o,--output", output, "profile to write; - is standard output")->capture_default_str();

    return smd::tools::run(app, argc, argv, [&] {
        if (calibrate->parsed()) {
            const smd::Take t = smd::read_any_take(translation), r = smd::read_any_take(rotation),
                            s = smd::read_any_take(slow);
            smd::recognition::CalibrationOptions calibration;
            calibration.user = user;
            const smd::Track& moving = smd::select_track(t, track_id, translation);
            const auto profile = smd::recognition::calibrate(moving, smd::select_track(r, track_id, rotation),
                                                             smd::select_track(s, track_id, slow),
                                                             smd::track_rate_hz(t, moving), calibration);
            smd::recognition::write_profile(profile, output);
            return smd::tools::kExitOk;
        }
        if (take_path.empty()) {
            std::cerr << "smd-recognize: error: a TAKE is required (see --help)\n";
            return smd::tools::kExitUsage;
        }
        if (relative_efforts && (laban_path.empty() || laban_path == "none")) {
            std::cerr << "smd-recognize: error: --relative-efforts reads efforts, which needs --laban MODEL "
                         "(e.g. --laban default)\n";
            return smd::tools::kExitUsage;
        }
        const smd::Take take = smd::read_any_take(take_path);
        if (library_path.empty()) library_path = smd::tools::bundled_data("actions/default.library.json");
        const smd::Library library = smd::read_library(library_path);
        smd::tools::check_library_patterns(library, library_path);
        if (!profile_path.empty()) {
            const auto profile = smd::recognition::read_profile(profile_path);
            if (std::abs(take.rate_hz - profile.rate_hz) > 0.2 * profile.rate_hz)
                std::cerr << "smd-recognize: warning: " << smd::display_name(take_path) << " was recorded at "
                          << take.rate_hz << " Hz but profile " << profile_path << " at " << profile.rate_hz
                          << " Hz; thresholds may not fit this device\n";
            options.segmenter = smd::recognition::params_from(profile, options.segmenter);
        }
        options.segmenter.smooth = smooth;
        options.templates.enabled = !no_templates;
        options.matcher.mode =
            mode == "greedy" ? smd::recognition::MatchMode::greedy : smd::recognition::MatchMode::global;
        options.record_tokens = tokens;
        // Read the model before the work, so a bad one fails fast.
        std::optional<smd::laban::LabanModel> laban;
        if (!laban_path.empty() && laban_path != "none")
            laban = smd::laban::read_laban_model(
                smd::tools::laban_model_file("--laban", laban_path, {"default", "none"}));
        smd::ActionList actions = smd::recognition::recognize(take, library, options);
        for (const std::string& w : smd::tools::empty_track_warnings(take, actions, smd::display_name(take_path),
                                                                     options.segmenter.alpha_seconds))
            std::cerr << "smd-recognize: warning: " << w << "\n";
        if (laban) {
            smd::laban::ClassifyOptions classify;
            if (relative_efforts) classify.neutral = smd::tools::neutral_performer(library);
            smd::tools::within_file(smd::display_name(take_path),
                                    [&] { return smd::laban::classify_actions(*laban, take, actions, classify); });
        }
        actions.take = smd::display_name(take_path);
        actions.library = library_path;
        smd::write_actions(actions, output);
        return smd::tools::kExitOk;
    });
}
