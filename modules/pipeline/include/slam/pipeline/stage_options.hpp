#pragma once
// Every stage's options, for code that configures the whole pipeline; each
// stage's own header is beside this one.
#include "slam/pipeline/localize_stage_options.hpp"
#include "slam/pipeline/map_check_options.hpp"
#include "slam/pipeline/refine_stage_options.hpp"
#include "slam/pipeline/slam_stage_options.hpp"
#include "slam/pipeline/texture_stage_options.hpp"
