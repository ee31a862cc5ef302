// The scene simulator behind gentrack-sim: people walking on a ground plane
// seen by a perspective camera, static occluders, and a detector model that
// turns the people into noisy, incomplete, partly false detections. It also
// renders the frames (textured figures on a textured ground) so that
// appearance descriptors such as HoG have something to work with.
//
// Everything is a pure function of the parameters and the seed: the
// simulator has its own generator (splitmix64, Box-Muller normals, Knuth
// Poisson), never std::random_device or a std distribution, so a seed gives
// the same files with any standard library. Independent streams drive the
// layout (occluders, ground texture), the motion, the looks and the
// detector: the occluders and the detector never change where people walk,
// and rendering never changes the truth or the detections.
//
// The model, in short:
//  * Camera: a pinhole over a flat ground. A foot at image row v stands at
//    depth Z = f * cam_h / (v - horizon), so the box height of a person grows
//    linearly with v: h = height_slope * (v - horizon) * (person height /
//    1.7 m). Boxes have aspect (w / h) 0.36-0.44.
//  * People walk in groups of 1-4 (a shared position, heading and speed;
//    members keep small offsets across the heading that wobble slowly) from
//    an entry on one border to a goal beyond another, so paths cross. The
//    heading follows the goal direction plus a deviation that jumps at turn
//    events and relaxes smoothly, with a bounded turn rate; speed changes at
//    random and groups stop for a few seconds and restart, with bounded
//    acceleration; nearby groups push each other apart.
//  * Arrivals: Poisson, at the smoothed departure rate plus a term
//    proportional to the missing people, so the count stays near `targets`.
//    A person is removed once its box has left the image.
//  * Visibility: the fraction of the box that is inside the image and not
//    covered by an occluder or by a person in front (a lower foot row; ties
//    by id). Occluders are always in front.
//  * Detector: miss probability rising as visibility falls (never detected
//    at visibility 0), runs of misses, box noise of a few per cent of the
//    size with rare outliers, confidences 0.6-0.95 when fully visible and
//    lower when occluded, false positives (Poisson per frame; mostly
//    confidence 0.01-0.4, some higher; some are part-boxes next to a real
//    person). Detections are not clipped to the image.
#ifndef GENTRACK_TOOLS_SCENE_SIM_HPP
#define GENTRACK_TOOLS_SCENE_SIM_HPP

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gentrack/gentrack.h"

namespace gtk {

enum class OccluderKind { Pillar, Tree, Wall };

// A static occluder: an image rectangle (pixels) that hides whatever is
// behind it.
struct Occluder {
    float x, y, w, h;
    OccluderKind kind;
};

struct SimParams {
    std::string name = "street";  // preset name (informational)
    int width = 1920;             // image size, pixels
    int height = 1080;
    double fps = 30.0;            // frames per second (motion is in m/s)
    int frames = 600;             // sequence length
    int targets = 40;             // people in the scene, on average

    // camera: rows are image rows in pixels (they may lie outside the image)
    double horizon = -300.0;      // row of the horizon (box height 0 there)
    double height_slope = 0.22;   // box height of a 1.7 m person per row below the horizon
    double far_row = 0.0;         // foot row of the far edge of the walking area
    double near_row = 1560.0;     // foot row of the near edge (may be below the image)

    // motion
    double speed_mean = 1.3;      // preferred walking speed, m/s
    double speed_sd = 0.2;
    double group_fraction = 0.3;  // share of arrivals that are groups of 2-4
    double turn_rate = 0.15;      // turn events per second and group
    double stop_rate = 0.03;      // stops per second and group
    double stop_seconds = 2.5;    // mean stop duration
    double speed_change_rate = 0.1; // preferred-speed changes per second

    // occluders: `occluder_count` random ones, then the fixed `occluders`
    int occluder_count = 4;
    std::vector<Occluder> occluders;

    // detector
    double recall = 0.92;         // detection probability of a fully visible person
    double box_noise = 0.04;      // box noise, standard deviation as a fraction of the size
    double fp_per_frame = 1.5;    // mean false positives per frame
    double fp_high_fraction = 0.15; // share of false positives with confidence 0.4-0.75
    double miss_run_rate = 0.01;  // per person and frame: start of a 2-8 frame run of misses
    double min_detect_height = 24.0; // boxes lower than this (pixels) are detected less often
};

// Names accepted by preset(), the default first ("street", "robot", "crowd").
std::vector<std::string> preset_names();

// robot: 640x480, 15 fps, 300 frames, ~8 people close to a low camera,
//        2 occluders;
// street: 1920x1080, 30 fps, 600 frames, ~40 people, 4 occluders (default);
// crowd: 1920x1080, 25 fps, 500 frames, ~240 people, 6 occluders.
// Throws std::invalid_argument naming the valid presets for any other name.
SimParams preset(const std::string &name);

// Changes the image size. The camera rows and the fixed occluders scale with
// the height (so people keep their size relative to the image height); a
// wider image shows more ground. Does not validate.
void set_image_size(SimParams &p, int width, int height);

// Throws std::invalid_argument with a message naming the bad field.
void validate(const SimParams &p);

// A person whose box intersects the image in the current frame.
struct Truth {
    int id;                       // 1-based, unique over the sequence
    int group;                    // group id (members of a group share it)
    float x, y, w, h;             // box, pixels (may extend outside the image)
    float visibility;             // in [0, 1], see the model above
};

class Scene {
public:
    struct Frame {
        int index = 0;                          // 1-based frame number
        std::vector<Truth> truth;               // sorted by id
        std::vector<gentrack_detection> dets;   // class_id 1, in random order
        std::vector<int> det_truth;             // per detection: truth id, or -1 (false positive)
    };

    // Validates the parameters (std::invalid_argument) and places the
    // occluders and the initial people; frame_index() is 0.
    Scene(const SimParams &params, uint64_t seed);
    ~Scene();
    Scene(Scene &&) noexcept;
    Scene &operator=(Scene &&) noexcept;
    Scene(const Scene &) = delete;
    Scene &operator=(const Scene &) = delete;

    // Advances to the next frame (the first call gives frame 1).
    Frame step();

    // Draws the current frame into img (re-allocated to height x width,
    // CV_8UC3, BGR): ground, people back to front, occluders on top. Draws
    // nothing of the detector. Not thread-safe on one Scene (it caches the
    // background on first use).
    void render(cv::Mat &img) const;

    int frame_index() const;                    // frame of the last step(), 0 before
    int people_alive() const;                   // people in the world, seen or still entering
    const SimParams &params() const;
    const std::vector<Occluder> &occluders() const; // random ones and the fixed ones

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct SequenceSummary {
    int frames = 0;
    int people = 0;               // distinct ids in gt.txt
    int max_at_once = 0;          // most gt rows in one frame
    std::size_t gt_rows = 0;
    std::size_t detections = 0;
};

// Writes a MOTChallenge sequence folder: dir/seqinfo.ini (name = the folder
// name), dir/gt/gt.txt (frame,id,x,y,w,h,1,1,visibility), dir/det/det.txt
// (frame,-1,x,y,w,h,conf,-1,-1,-1) and, with images, dir/img1/000001.jpg...
// (JPEG quality 90). Creates the folders; overwrites those files and leaves
// anything else in place. Writes progress lines ("\r...") to *progress when
// it is not null. Throws std::invalid_argument for bad parameters and
// std::runtime_error (naming the file) for I/O failures.
SequenceSummary write_sequence(const std::string &dir, const SimParams &params, uint64_t seed,
                               bool images, std::ostream *progress = nullptr);

} // namespace gtk

#endif
