// gentrack-bench: times the tracker alone. Detections are loaded (or
// simulated) before the clock starts; only gentrack_step is timed. Prints one
// machine-readable line per run:
//   gentrack-bench seq=NAME frames=N repeat=R ms_mean=.. ms_median=.. ms_p90=.. ms_p99=.. ...
// then, per stage of gentrack_step (gentrack_set_clock), one line
//   stage=NAME ms_median=.. ms_p90=.. ms_p99=.. ms_mean=.. share=..
// and, where Linux perf events are allowed (or with --callgrind, valgrind),
// instructions per frame.
#include <linux/perf_event.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "config_file.hpp"
#include "gentrack/gentrack.h"
#include "mot_io.hpp"
#include "scene_sim.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const char *kUsage =
    "usage: gentrack-bench [--seq DIR [--det FILE]] [--preset NAME] [--frames N] [--repeat R]\n"
    "                      [--seed N] [--targets N] [--config FILE]\n"
    "                      [--assoc auto|clustered|region|global] [--times FILE|-] [--no-stages]\n"
    "                      [--callgrind]\n"
    "\n"
    "Times gentrack_step alone, detections preloaded. Without --seq it simulates a\n"
    "scene with gentrack-sim's model (preset 'street' unless --preset; --targets sets\n"
    "its mean number of people), so it needs no files. Prints per run one line of\n"
    "key=value pairs (median, p90, p99 per frame...), one line per pipeline stage\n"
    "(from gentrack_set_clock; --no-stages runs without the clock) and\n"
    "instructions per frame where Linux perf events are allowed\n"
    "(instructions_per_frame=unavailable otherwise; instructions_source says\n"
    "which). --callgrind: where perf cannot count, one more run of the same\n"
    "scene under valgrind's callgrind counts gentrack_step's instructions\n"
    "(inclusive, every frame; deterministic, about 50 times a plain run).\n"
    "--times writes each frame's milliseconds, one per line, of the last run\n"
    "(- for standard output).\n";

// Nanoseconds of the steady clock: the tracker's per-stage clock.
uint64_t now_ns(void *)
{
    return (uint64_t)std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

const char *const kStageNames[] = {"ingest", "camera", "predict+neighbours", "sampling", "pso",
                                   "grid+labelling", "costs", "assignment", "update"};
static_assert(sizeof kStageNames / sizeof kStageNames[0] == GENTRACK_STAGE_COUNT,
              "a name for every gentrack_stage, in order");

// A user-space instruction counter of this thread (perf_event_open), or -1.
struct InstructionCounter {
    int fd = -1;
    InstructionCounter()
    {
        perf_event_attr a{};
        a.type = PERF_TYPE_HARDWARE;
        a.size = sizeof(a);
        a.config = PERF_COUNT_HW_INSTRUCTIONS;
        a.disabled = 1;
        a.exclude_kernel = 1;
        a.exclude_hv = 1;
        fd = (int)syscall(SYS_perf_event_open, &a, 0, -1, -1, 0);
    }
    ~InstructionCounter()
    {
        if (fd >= 0)
            close(fd);
    }
    void start() const
    {
        if (fd >= 0) {
            ioctl(fd, PERF_EVENT_IOC_RESET, 0);
            ioctl(fd, PERF_EVENT_IOC_ENABLE, 0);
        }
    }
    long long stop() const
    {
        long long v = -1;
        if (fd < 0)
            return -1;
        ioctl(fd, PERF_EVENT_IOC_DISABLE, 0);
        if (read(fd, &v, sizeof(v)) != (ssize_t)sizeof(v))
            return -1;
        return v;
    }
};

[[noreturn]] void die(const std::string &m)
{
    std::cerr << "gentrack-bench: " << m << "\n";
    std::exit(2);
}

long parse_long(const std::string &flag, const std::string &v, long lo)
{
    char *end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || x < lo)
        die(flag + " needs an integer >= " + std::to_string(lo) + ", got '" + v + "'");
    return x;
}

// gentrack_step's instructions per frame of the same scene, counted by
// callgrind in a child run of this program (args: this run's options without
// --callgrind), or -1 (with a line on stderr saying why) when that fails.
double callgrind_instructions(const std::vector<std::string> &args, int n_frames)
{
    auto fail = [](const std::string &why) {
        std::cerr << "gentrack-bench: --callgrind: " << why << "; instructions_per_frame=unavailable\n";
        return -1.0;
    };
    char self[4096];
    const ssize_t len = readlink("/proc/self/exe", self, sizeof(self) - 1);
    if (len <= 0 || n_frames <= 0)
        return fail("cannot find this program (/proc/self/exe) or no frames");
    self[len] = '\0';
    // a private folder for the output file (mkdtemp: no name another process
    // can predict or share)
    std::error_code ec;
    std::string dir = (fs::temp_directory_path(ec) / "gentrack-bench-XXXXXX").string();
    if (ec || !mkdtemp(dir.data()))
        return fail("cannot make a temporary folder");
    const std::string out = dir + "/callgrind.out";
    std::vector<std::string> cmd = {"valgrind", "--tool=callgrind", "--toggle-collect=gentrack_step",
                                    "--callgrind-out-file=" + out, self};
    cmd.insert(cmd.end(), args.begin(), args.end());
    cmd.insert(cmd.end(), {"--repeat", "1", "--no-stages"});
    std::vector<char *> argv;
    for (auto &a : cmd)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, (dir + "/valgrind.log").c_str(), O_WRONLY | O_CREAT, 0600);
    pid_t pid;
    const int rc = posix_spawnp(&pid, "valgrind", &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    std::string why;
    double total = -1;
    if (rc != 0) {
        why = "valgrind not found";
    } else if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        why = "the callgrind run failed";
        std::ifstream log(dir + "/valgrind.log");
        std::string line, last;
        while (std::getline(log, line))
            if (!line.empty())
                last = line;
        if (!last.empty())
            why += " (" + last + ")";
    } else {
        std::ifstream in(out);
        std::string line;
        while (std::getline(in, line))
            if (line.rfind("summary:", 0) == 0)
                total = std::strtod(line.c_str() + 8, nullptr);
        // 0: callgrind never entered gentrack_step (a stripped binary has no
        // symbol to toggle on)
        if (!(total > 0))
            why = "callgrind counted nothing in gentrack_step (stripped binary?)";
    }
    fs::remove_all(dir, ec);
    return why.empty() ? total / n_frames : fail(why);
}

double pct(std::vector<double> v, double q)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[(size_t)std::lround(q * (double)(v.size() - 1))];
}

} // namespace

int main(int argc, char **argv)
{
    std::string seqdir, det, preset = "street", config, times_path;
    bool stages = true;
    long targets = -1;
    bool have_assoc = false;
    uint32_t assoc_mode = GENTRACK_ASSOC_AUTO;
    long frames = 0, repeat = 3;
    uint64_t seed = 1;
    bool use_callgrind = false;
    std::vector<std::string> child_args; // the options again, for a --callgrind child run
    for (int i = 1; i < argc; i++) {
        const std::string a = argv[i];
        if (a == "--callgrind") {
            use_callgrind = true;
            continue;
        }
        const bool flag = a == "--no-stages" || a == "--help" || a == "-h";
        if (a != "--times") { // the child writes no --times file: only the timed runs do
            child_args.push_back(a);
            if (!flag && i + 1 < argc)
                child_args.push_back(argv[i + 1]);
        }
        auto value = [&]() -> std::string {
            if (i + 1 >= argc)
                die(a + " needs a value");
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            return 0;
        } else if (a == "--seq") seqdir = value();
        else if (a == "--det") det = value();
        else if (a == "--preset") preset = value();
        else if (a == "--frames") frames = parse_long(a, value(), 1);
        else if (a == "--repeat") repeat = parse_long(a, value(), 1);
        else if (a == "--seed") seed = (uint64_t)parse_long(a, value(), 0);
        else if (a == "--config") config = value();
        else if (a == "--times") times_path = value();
        else if (a == "--no-stages") stages = false;
        else if (a == "--targets") targets = parse_long(a, value(), 0);
        else if (a == "--assoc") {
            const std::string m = value();
            try {
                assoc_mode = gtk::parse_assoc_mode(m);
            } catch (const std::exception &e) {
                die(e.what());
            }
            have_assoc = true;
        }
        else die("unknown option '" + a + "' (see --help)");
    }

    try {
        // frames 1..n_frames are stepped; by_frame holds those with detections
        std::vector<gtk::FrameDets> by_frame;
        int n_frames = 0;
        std::string name;
        int width, height;
        double fps = 30.0;
        if (!seqdir.empty()) {
            const gtk::SeqInfo seq = gtk::read_seqinfo((fs::path(seqdir) / "seqinfo.ini").string());
            const gtk::DetFile d =
                gtk::read_detections(det.empty() ? (fs::path(seqdir) / "det" / "det.txt").string() : det, seq);
            by_frame = gtk::by_frame(d, seq.seq_length);
            n_frames = by_frame.empty() ? 0 : by_frame.back().frame;
            name = seq.name;
            width = seq.width;
            height = seq.height;
            fps = seq.frame_rate;
        } else {
            gtk::SimParams p = gtk::preset(preset);
            if (frames > 0)
                p.frames = (int)frames;
            if (targets >= 0)
                p.targets = (int)targets;
            gtk::Scene scene(p, seed);
            for (int f = 0; f < p.frames; f++)
                by_frame.push_back(gtk::FrameDets{f + 1, scene.step().dets});
            n_frames = p.frames;
            name = "sim-" + preset;
            width = p.width;
            height = p.height;
            fps = p.fps;
        }
        if (frames > 0 && frames < n_frames) {
            n_frames = (int)frames;
            while (!by_frame.empty() && by_frame.back().frame > n_frames)
                by_frame.pop_back();
        }

        gentrack_config cfg;
        gentrack_config_default(&cfg);
        cfg.image_width = (uint32_t)width;
        cfg.image_height = (uint32_t)height;
        cfg.frame_rate = (float)fps;
        if (!config.empty())
            gtk::apply_config_file(config, cfg);
        if (have_assoc)
            cfg.assoc_mode = assoc_mode;
        if (gentrack_status st = gentrack_config_validate(&cfg); st != GENTRACK_OK)
            die(std::string("configuration: ") + gentrack_strerror(st));
        const size_t need = gentrack_mem_size(&cfg);
        std::vector<uint64_t> arena((need + 7) / 8);

        size_t n_dets = 0;
        for (const auto &f : by_frame)
            n_dets += f.dets.size();
        const InstructionCounter icount;
        // perf counts each run itself; without it, --callgrind counts once
        const double cg_ipf = icount.fd < 0 && use_callgrind ? callgrind_instructions(child_args, n_frames) : -1;
        for (long r = 0; r < repeat; r++) {
            gentrack_tracker *trk = nullptr;
            if (gentrack_status st = gentrack_init(&trk, &cfg, arena.data(), need); st != GENTRACK_OK)
                die(std::string("gentrack_init: ") + gentrack_strerror(st));
            if (stages && gentrack_set_clock(trk, now_ns, nullptr) != GENTRACK_OK)
                die("gentrack_set_clock failed");
            std::vector<double> ms;
            std::vector<std::vector<double>> stage_ms(GENTRACK_STAGE_COUNT);
            ms.reserve((size_t)n_frames);
            uint64_t tracks = 0, costs = 0, masks = 0, clusters = 0, shared = 0, splits = 0, problems = 0;
            uint32_t largest_cluster = 0, largest_problem = 0;
            long long instructions = 0;
            size_t next = 0; // the element of by_frame for a frame not yet stepped
            for (int i = 0; i < n_frames; i++) {
                const int frame = i + 1;
                const gentrack_detection *dets = nullptr;
                uint32_t n_in = 0;
                if (next < by_frame.size() && by_frame[next].frame == frame) {
                    dets = by_frame[next].dets.data();
                    n_in = (uint32_t)by_frame[next].dets.size();
                    next++;
                }
                gentrack_result res;
                icount.start();
                const auto t0 = Clock::now();
                const gentrack_status st = gentrack_step(trk, dets, n_in, (uint32_t)frame, &res);
                ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
                const long long ins = icount.stop();
                instructions = ins < 0 || instructions < 0 ? -1 : instructions + ins;
                if (st != GENTRACK_OK)
                    die("gentrack_step: " + std::string(gentrack_strerror(st)));
                for (int k = 0; k < GENTRACK_STAGE_COUNT; k++)
                    stage_ms[k].push_back((double)res.stage_ticks[k] * 1e-6);
                tracks += res.n_tracks;
                costs += res.counters.cost_evaluations;
                masks += res.counters.mask_tests;
                clusters += res.counters.clusters;
                shared += res.counters.shared_detections;
                splits += res.counters.clusters_split;
                problems += res.counters.problems;
                largest_cluster = std::max(largest_cluster, res.counters.largest_cluster);
                largest_problem = std::max(largest_problem, res.counters.largest_problem);
            }
            double sum = 0;
            for (double x : ms)
                sum += x;
            const double n = (double)ms.size();
            const std::string ipf =
                instructions >= 0 ? std::to_string((long long)std::llround((double)instructions / n))
                : cg_ipf >= 0     ? std::to_string((long long)std::llround(cg_ipf))
                                  : "unavailable";
            const char *isrc = instructions >= 0 ? "perf" : cg_ipf >= 0 ? "callgrind" : "none";
            std::printf("gentrack-bench seq=%s frames=%zu run=%ld ms_mean=%.4f ms_median=%.4f ms_p90=%.4f "
                        "ms_p99=%.4f ms_max=%.4f instructions_per_frame=%s dets_per_frame=%.1f "
                        "tracks_per_frame=%.1f costs_per_frame=%.1f "
                        "mask_tests_per_frame=%.1f clusters_per_frame=%.1f largest_cluster=%u "
                        "shared_dets_per_frame=%.2f splits=%llu problems_per_frame=%.1f largest_problem=%u "
                        "assoc_mode=%u arena_bytes=%zu particles=%u pso_iterations=%u stage_clock=%s "
                        "instructions_source=%s\n",
                        name.c_str(), ms.size(), r + 1, sum / n, pct(ms, 0.5), pct(ms, 0.9), pct(ms, 0.99),
                        *std::max_element(ms.begin(), ms.end()), ipf.c_str(), (double)n_dets / n,
                        (double)tracks / n, (double)costs / n, (double)masks / n, (double)clusters / n,
                        largest_cluster, (double)shared / n, (unsigned long long)splits, (double)problems / n,
                        largest_problem, cfg.assoc_mode, need, cfg.particles, cfg.pso_iterations,
                        stages ? "on" : "off", isrc);
            if (stages) {
                double total = 0;
                std::vector<double> mean(GENTRACK_STAGE_COUNT);
                for (int k = 0; k < GENTRACK_STAGE_COUNT; k++) {
                    for (double x : stage_ms[k])
                        mean[k] += x;
                    mean[k] /= n;
                    total += mean[k];
                }
                for (int k = 0; k < GENTRACK_STAGE_COUNT; k++)
                    std::printf("stage=%s run=%ld ms_median=%.4f ms_p90=%.4f ms_p99=%.4f ms_mean=%.4f share=%.3f\n",
                                kStageNames[k], r + 1, pct(stage_ms[k], 0.5), pct(stage_ms[k], 0.9),
                                pct(stage_ms[k], 0.99), mean[k], total > 0 ? mean[k] / total : 0.0);
            }
            if (!times_path.empty() && r + 1 == repeat) {
                FILE *fp = times_path == "-" ? stdout : std::fopen(times_path.c_str(), "w");
                if (!fp)
                    die("--times: cannot write " + times_path);
                for (double x : ms)
                    std::fprintf(fp, "%.6f\n", x);
                if (fp != stdout && std::fclose(fp) != 0)
                    die("--times: cannot write " + times_path);
            }
        }
    } catch (const std::exception &e) {
        std::cerr << "gentrack-bench: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
