#pragma once
// What the participant's page draws for one trajectory: the states of a built-in environment's
// trajectory (regenerated from its item seed), or the address of a user's media file.

#include "study/study_file.hpp"

#include <dpb/study/study.hpp>

#include <nlohmann/json.hpp>

namespace dpb::study_tool {

// The drawing of trajectory `id` (a column of the study's features) as JSON, by kind:
// - "driver": `dt`, `lanes` (x of the lane centres), `robot` and `other`: [x, y, heading, speed]
//   per step;
// - "tosser": `dt` and per frame (every 1/60 s) `ball` [y, z, angle] and `hand` [lift, tilt], with
//   the fixed geometry (`hand_base`, `paddle`, `ball_size`, `baskets`);
// - "avoiding": `path` (the end effector's waypoints [x, y, z]) and `boxes` / `capsules` of the
//   table, laptop and person;
// - "media": `media` (set by the server to the file's address) and `type` (image or video).
// Throws dpb::invalid_argument for an id out of range or an environment this build lacks.
nlohmann::json trajectory_drawing(const study_definition& definition, const dpb::study::study& study, Eigen::Index id);

}  // namespace dpb::study_tool
