#pragma once
// The Segmenter (thesis §4.2.2): a streaming state machine that turns one track's samples into
// motion tokens. Decisions: docs/decisions.md#422-tokenization (the reasons for the window, the still
// rule, the warm-up, ρ, α and the flicker rule, and the rules measured and not kept).
//
// Rules (thresholds are physical, converted per sample: docs/decisions.md#conventions):
//  - velocities across a window of velocity_window_seconds centred on the sample (default 70 ms):
//    with a = max(0, i − h), b = min(n − 1, i + h), h = velocity_half_window(rate),
//    v_i = q_i⁻¹ (p_b − p_a) / (t_b − t_a), ω_i = (q_i⁻¹ q_a) rotvec(q_a⁻¹ q_b) / (t_b − t_a), both in
//    sample i's frame. A classification waits h samples for its window.
//    With a window of 0 (the thesis's eq. 4.1): v_i = q_i⁻¹ (p_i − p_{i−1}) / Δt,
//    ω_i = rotvec(q_{i−1}⁻¹ q_i) / Δt (moving_frame.hpp), sample 0 taking the velocities of sample 1.
//  - still when |v| ≤ max(still_floor_speed, still_relative · S_v) and
//              |ω| ≤ max(still_floor_angular, still_relative · S_ω),
//    where S_v (S_ω) is the `reference_quantile` quantile of |v| (|ω|) over the samples before this one
//    that were classified as translations (rotations). The start of a take is judged once its speed
//    is known (warm-up: samples are held until kWarmupMinSeconds of them are kWarmupContrast times
//    faster than the held samples' 10th percentile and than the floor, or for warmup_seconds, or to
//    the take's end); before the first motion of a kind its S is otherwise 0 and the floor alone
//    decides. The estimate is causal (log histogram, 1/16-octave bins), so the batch function and the
//    streaming class are one computation. `reference_speed` / `reference_angular` > 0 replace the
//    estimates (live use with a known speed, tests). The floors are there for sensor noise: the
//    angular one can be generous (scaling a doodle does not change its rotation rates), the linear one
//    is the only part of the rule that is not scale invariant — it should stay below the slowest
//    intended motion at the smallest scale one draws (0.01 m/s is 8 % of the peak of a 0.25× stroke
//    of 0.5 m/s).
//  - otherwise translation when |v| ≥ ρ |ω| (ρ = 0.3 m/rad), else rotation; the chosen vector's axis
//    signs are +1 where its normalized component is ≥ axis_cos (cos π/3), −1 where ≤ −axis_cos, else
//    0. With axis_cos ≤ 1/√3 some axis always qualifies (a unit vector's largest component is
//    ≥ 1/√3 ≈ 0.577); above that, the largest component alone is taken.
//  - α = max(1, round(alpha_seconds · rate_hz)) samples (5 at 90 Hz, 3 at 60, 7 at 120, 14 at 250); a
//    run of identical classes emits a token at α + 1 samples, covering exactly those samples.
//  - flicker (absorb_flicker, on by default; off = the thesis's rule): the samples of a short run
//    absorbed between two runs of one class count towards that class. Tokens keep α + 1 samples
//    each: when the joined samples already make one, it is emitted on joining.
//  - optional Laplacian pre-smoothing of positions (smoothing.hpp, ends fixed): k iterations delay the
//    classification by k samples; streaming gives the same tokens as smooth_laplacian on the track.
//
// Scale range of ρ: the ratio test compares m/s with rad/s, so it is not scale invariant on its own.
// Pure translations (ω ≈ 0) and pure rotations about the prop's origin (v ≈ 0) are separated at every
// scale. A rotation about a pivot r metres from the prop origin has |v|/|ω| = r·s at scale s and stays a
// rotation while r·s < ρ (wrist pivot ≈ 0.1 m: up to 3×); a translation with incidental rotation noise
// ω_n stays a translation while s·|v| ≥ ρ ω_n (0.5 m/s strokes with 0.2 rad/s wobble: down to 0.12×).
// Users whose props or habits fall outside calibrate ρ (calibration.hpp).

#include <smd/recognition/token.hpp>
#include <smd/smoothing.hpp>
#include <smd/track.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace smd::recognition {

inline constexpr double kDefaultRho = 0.3;                 // m per rad (thesis θ = 300 mm/rad)
inline constexpr double kDefaultStillFloorSpeed = 0.01;    // m/s: above windowed tracker jitter (0.6 mm/sample → 8.5 mm/s)
inline constexpr double kDefaultStillFloorAngular = 0.15;  // rad/s (8.6°/s): the thesis's ε = 0.02 on ‖(v, ω)‖² is 0.14
inline constexpr double kDefaultStillRelative = 0.1;       // fraction of the take's moving speed
inline constexpr double kDefaultReferenceQuantile = 0.75;  // of the moving samples' speeds
inline constexpr double kDefaultAxisCos = 0.5;             // cos(π/3), thesis §4.2.2
inline constexpr double kDefaultAlphaSeconds = 5.0 / 90.0; // α = 5 samples on the 90 Hz HTC Vive
inline constexpr double kDefaultVelocityWindow = 0.07;      // s: velocities over ±35 ms (0 = per sample)
inline constexpr double kMaxVelocityWindow = 10.0;         // s
inline constexpr double kDefaultWarmupSeconds = 5.0;       // longest hold at a take's start (0 = none)
inline constexpr double kWarmupMinSeconds = 0.3;           // of motion that shows the take's speed
inline constexpr double kWarmupContrast = 4.0;             // motion's speed over the rest's (held p10)
inline constexpr int kMaxSmoothingIterations = 4096;       // streaming keeps one stage per iteration

struct SegmenterParams {
    double rho = kDefaultRho;
    double still_floor_speed = kDefaultStillFloorSpeed;
    double still_floor_angular = kDefaultStillFloorAngular;
    double still_relative = kDefaultStillRelative;
    double reference_quantile = kDefaultReferenceQuantile;
    double reference_speed = 0.0;   // m/s; > 0 fixes S_v instead of estimating it from the take
    double reference_angular = 0.0; // rad/s; > 0 fixes S_ω
    double axis_cos = kDefaultAxisCos;
    double alpha_seconds = kDefaultAlphaSeconds;
    double velocity_window_seconds = kDefaultVelocityWindow;
    double warmup_seconds = kDefaultWarmupSeconds;
    bool absorb_flicker = true;     // a run of ≤ α samples between two of one class joins them
    bool smooth = false;            // Laplacian pre-smoothing of positions
    LaplacianParams smoothing;

    // Throws smd::Error naming the first bad field.
    void validate() const;
};

// The thresholds one sample is classified with (the still ones already include the relative part).
struct Thresholds {
    double rho = kDefaultRho;
    double still_speed = kDefaultStillFloorSpeed;
    double still_angular = kDefaultStillFloorAngular;
    double axis_cos = kDefaultAxisCos;
};

// Per-sample classification of local velocities v (m/s) and ω (rad/s), the rules above.
Token classify(const glm::dvec3& v, const glm::dvec3& w, const Thresholds& thresholds) noexcept;

// α in samples for a device rate: max(1, round(alpha_seconds · rate_hz)). Throws smd::Error when
// either is not positive and finite.
std::size_t sensitivity_samples(double rate_hz, double alpha_seconds = kDefaultAlphaSeconds);
// Half-width h of the velocity window in samples: round(window_seconds · rate_hz / 2) (for the default
// 0.07 s: 3 at 90 Hz, 2 at 60, 9 at 250); 0 means per-sample differences. Throws smd::Error for a bad
// rate or a window outside [0, kMaxVelocityWindow].
std::size_t velocity_half_window(double rate_hz, double window_seconds = kDefaultVelocityWindow);

class Segmenter {
public:
    // Throws smd::Error for a non-positive rate or invalid params.
    explicit Segmenter(double rate_hz, const SegmenterParams& params = {});

    // Feeds the next sample. Returns false, ignoring the sample (it gets no index), when its time is
    // not finite or does not increase, or after finish(). Never throws except std::bad_alloc when the
    // token list grows.
    bool push(const Sample& sample);
    // Ends the take: flushes the smoothing look-ahead; the unfinished run is dropped.
    void finish();
    // Forgets everything (tokens, statistics, look-ahead): a fresh segmenter with the same settings.
    void reset() noexcept;

    // Tokens emitted so far and not yet taken, in order.
    const std::vector<TokenEvent>& tokens() const noexcept { return m_tokens; }
    std::vector<TokenEvent> take_tokens();

    double rate_hz() const noexcept { return m_rate_hz; }
    const SegmenterParams& params() const noexcept { return m_params; }
    std::size_t alpha() const noexcept { return m_alpha; }
    // Samples of look-ahead before a pushed sample is classified (the smoothing iterations and the
    // velocity window's half-width), after the warm-up.
    std::size_t delay() const noexcept { return m_stages.size() + m_half_window; }
    // Samples accepted by push() so far.
    std::size_t samples() const noexcept { return m_pushed; }
    // The thresholds the next classified sample would use (after the statistics seen so far).
    Thresholds thresholds() const noexcept;

    // Quantile estimate over a fixed log-scale histogram (1/16 octave from 2^-20 to 2^12), O(1)
    // amortized per insertion, constant memory. Exact scaling by powers of two shifts it exactly.
    class SpeedQuantile {
    public:
        static constexpr std::size_t kBins = 512;
        explicit SpeedQuantile(double quantile = kDefaultReferenceQuantile) noexcept : m_quantile(quantile) {}
        void insert(double speed) noexcept;
        // The quantile's bin centre; 0 before any insertion.
        double value() const noexcept;
        std::uint64_t count() const noexcept { return m_total; }
        void clear() noexcept;

    private:
        std::array<std::uint64_t, kBins> m_count{};
        std::uint64_t m_total = 0;
        std::uint64_t m_below = 0; // insertions in bins below m_bin
        std::size_t m_bin = 0;     // bin holding the quantile's rank
        double m_quantile;
    };

private:
    // One Jacobi iteration of Laplacian smoothing as a stream stage (one sample of delay). Only
    // positions are smoothed; times and orientations wait in m_delayed.
    struct SmoothingStage {
        glm::dvec3 older{0.0};
        glm::dvec3 previous{0.0};
        std::size_t count = 0;
    };

    void feed(std::size_t level, glm::dvec3 position);
    void consume(const Sample& sample);
    void windowed_step(std::size_t index, std::size_t last);
    void step(std::size_t index, double t, const glm::dvec3& v, const glm::dvec3& w);
    void classify_sample(std::size_t index, double t, const glm::dvec3& v, const glm::dvec3& w, double sv,
                         double sw, const Thresholds& thresholds);
    void end_warmup(double moving);

    SegmenterParams m_params;
    double m_rate_hz;
    std::size_t m_alpha;
    std::vector<SmoothingStage> m_stages;
    std::vector<Sample> m_delayed;  // ring of the last delay() + 1 raw samples (smoothing only)

    // Raw input.
    std::size_t m_pushed = 0;
    double m_last_time = 0.0;
    bool m_finished = false;

    // Velocity stage (after smoothing).
    std::size_t m_half_window = 0;
    // Warm-up: samples held until the take's speed is known.
    struct Held {
        std::size_t index;
        double t;
        glm::dvec3 v;
        glm::dvec3 w;
        double sv;
        double sw;
    };
    bool m_warming = false;
    std::size_t m_warmup_min = 0;
    std::size_t m_warmup_max = 0;
    std::vector<Held> m_held;
    std::vector<double> m_held_speeds;  // scratch of the contrast test
    std::vector<Sample> m_window;  // ring holding the last 2h + 1 samples (windowed velocities only)
    Sample m_previous;
    std::size_t m_consumed = 0;

    SpeedQuantile m_speed;
    SpeedQuantile m_angular;

    // The current run.
    Token m_run_token = kStill;
    bool m_run_emitted = false;  // the last sample ended a token of m_run_token
    struct Interrupted {
        Token token = kStill;
        std::size_t count = 0;
        std::size_t first = 0;
        double t0 = 0.0;
        bool valid = false;
    };
    Interrupted m_interrupted;   // the run the current short one interrupted
    std::vector<double> m_times; // ring of the times of the last classified samples
    std::size_t m_run_count = 0;
    std::size_t m_run_first = 0;
    double m_run_t0 = 0.0;

    std::vector<TokenEvent> m_tokens;
};

// The Segmenter over a whole track (the samples in order, then finish()); with params.smooth the track
// is smoothed by smooth_laplacian first. Throws smd::Error naming the track and sample when time does
// not strictly increase, or for bad params.
std::vector<TokenEvent> segment(const Track& track, double rate_hz, const SegmenterParams& params = {});

} // namespace smd::recognition
