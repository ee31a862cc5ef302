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
//  * Moving camera (the robot-moving and street-pan presets): the camera
//    stays level at its height (verticals stay vertical, the horizon row
//    stays put) and turns about the vertical axis, yaw(t) = pan_rate t +
//    pan_amplitude sin(2 pi t / pan_period) plus a small random shake; it
//    drives at cam_speed along its smoothed view direction. Frame f is at
//    t = (f - 1) / fps. The people live on the ground in world coordinates
//    (the camera of frame 1 at the origin, looking along +Z): entries, exits
//    and the initial people are placed relative to the view of the frame,
//    and the boxes are the projections into the moving camera, exactly. A
//    person out of view stays in the world for 4 s (panning back shows them
//    again, same id) and is then forgotten. Occluders are image rectangles,
//    so a moving camera has none (validate() refuses them). The ground of a
//    moving camera is rendered per frame from world coordinates (paving
//    tiles, joints and scattered marks: corners that move with the ground)
//    plus per-frame sensor noise; rows above the horizon show a backdrop at
//    infinity, which follows the rotation only.
//  * Camera motion files: frame f's ground homography H maps a static ground
//    point's image position in frame f - 1 to its position in frame f
//    (exact; ground_homography()); affine_fit() is its least-squares 2x3
//    approximation over the image. write_sequence() writes both per frame.
#ifndef GENTRACK_TOOLS_SCENE_SIM_HPP
#define GENTRACK_TOOLS_SCENE_SIM_HPP

#include <array>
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

    // camera: focal length and motion (all motion 0: a still camera, the
    // camera of every preset but robot-moving and street-pan)
    double focal = 1000.0;        // focal length, pixels (the depth of a row is focal * cam height / (row - horizon))
    double cam_speed = 0.0;       // m/s forward, along the (smoothed) view direction
    double pan_rate = 0.0;        // steady turn, degrees per second (positive: to the right)
    double pan_amplitude = 0.0;   // yaw oscillation amplitude, degrees
    double pan_period = 10.0;     // seconds per yaw oscillation
    double shake = 0.0;           // random yaw shake, degrees (standard deviation; ~0.3 s correlation)
};

// Does the camera move (cam_speed, pan_rate, pan_amplitude or shake not 0)?
bool camera_moves(const SimParams &p);

// Where the camera is in one frame: on the ground at (x, z), metres, in the
// world of frame 1's camera (x right, z forward), turned by yaw radians
// (positive: to the right, towards +x).
struct CameraPose {
    double x = 0.0, z = 0.0, yaw = 0.0;
};

// Row-major 3x3 matrices and 2x3 affines in image pixels (the coordinates of
// gt.txt: x right, y down, (0, 0) the top-left corner of the image).
using Mat3 = std::array<double, 9>;
using Affine = std::array<double, 6>;

// The projection of the ground of camera pose c: (u w, v w, w) = G (X, Z, 1)
// for a ground point (X, Z), metres; w is the point's depth (> 0 in front).
Mat3 ground_to_image(const SimParams &p, const CameraPose &c);

// The image motion of the ground from pose `from` to pose `to`: a static
// ground point at image (x, y) under `from` is at (x', y') under `to` with
// (x' w, y' w, w) = H (x, y, 1). Exact; scaled so that h33 = 1 (unless the
// image's top-left corner maps to the horizon: then the largest entry is 1).
Mat3 ground_homography(const SimParams &p, const CameraPose &from, const CameraPose &to);

// The least-squares affine x' = a11 x + a12 y + a13, y' = a21 x + a22 y + a23
// of H over a 32 x 24 grid of the image: the points that show the ground
// (below the horizon) and stay in front of the camera (all of them when
// fewer than 6 do).
Affine affine_fit(const SimParams &p, const Mat3 &h);

// Mean and largest displacement, pixels, that H gives the same grid points.
void homography_displacement(const SimParams &p, const Mat3 &h, double &mean, double &max);

// Names accepted by preset(), the default first ("street", "robot", "crowd",
// "robot-moving", "street-pan").
std::vector<std::string> preset_names();

// robot: 640x480, 15 fps, 300 frames, ~8 people close to a low camera,
//        2 occluders;
// street: 1920x1080, 30 fps, 600 frames, ~40 people, 4 occluders (default);
// crowd: 1920x1080, 25 fps, 500 frames, ~240 people, 6 occluders;
// robot-moving: 640x480, 15 fps, 300 frames, ~8 people, a camera 2.8 m up
//        on a robot driving at 1 m/s and sweeping its view +-20 degrees
//        (6 s period, up to 20.9 deg/s) with 0.25 degree shake; the ground
//        fills the image (60 degree wide lens); static ground moves 11.5
//        px/frame on average;
// street-pan: the street scene (no occluders) from a camera on a pole
//        panning +-20 degrees (10 s period, up to 12.6 deg/s), 0.1 degree
//        shake; static ground moves 6.5 px/frame on average.
// Throws std::invalid_argument naming the valid presets for any other name.
SimParams preset(const std::string &name);

// Changes the image size. The camera rows and the fixed occluders scale with
// the height (so people keep their size relative to the image height); a
// wider image shows more ground. A moving camera's focal length scales with
// the height too, so that its view and its image motion stay the same (a
// still camera's stays, as it always has). Does not validate.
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

    // The camera of the current frame (before the first step(): frame 1's).
    CameraPose camera() const;
    // A ground point (X, Z), metres, in the current frame's image: false
    // (u, v untouched) when it is not in front of the camera.
    bool project(double X, double Z, double &u, double &v) const;
    // The ground point seen at image (u, v) in the current frame: false when
    // the row is not below the horizon.
    bool ground_point(double u, double v, double &X, double &Z) const;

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
    double camera_px = 0.0;       // mean image motion of the ground per frame, pixels (0: still camera)
    double camera_px_max = 0.0;   // largest, over the frames and the image
};

// Writes a MOTChallenge sequence folder: dir/seqinfo.ini (name = the folder
// name), dir/gt/gt.txt (frame,id,x,y,w,h,1,1,visibility), dir/det/det.txt
// (frame,-1,x,y,w,h,conf,-1,-1,-1), the camera motion, one line per frame
// (frame 1: identity; a still camera: identity throughout), as
// dir/cmc.txt (frame,h11,h12,h13,h21,h22,h23,h31,h32,h33: ground_homography
// from the previous frame) and dir/cmc_affine.txt (frame,a11,a12,a13,a21,a22,a23:
// its affine_fit), numbers in the shortest form that reads back exactly, and,
// with images, dir/img1/000001.jpg... (JPEG quality 90). Creates the
// folders; overwrites those files and leaves anything else in place. Writes progress lines ("\r...") to *progress when
// it is not null. Throws std::invalid_argument for bad parameters and
// std::runtime_error (naming the file) for I/O failures.
SequenceSummary write_sequence(const std::string &dir, const SimParams &params, uint64_t seed,
                               bool images, std::ostream *progress = nullptr);

} // namespace gtk

#endif
