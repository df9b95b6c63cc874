// Everything of the navigation simulator in one include.
#pragma once
#include "iaofc/sim/apf.hpp"
#include "iaofc/sim/batch.hpp"
#include "iaofc/sim/controller.hpp"
#include "iaofc/sim/dwa.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/fuzzy_controller.hpp"
#include "iaofc/sim/geometry.hpp"
#include "iaofc/sim/map.hpp"
#include "iaofc/sim/obstacle_memory.hpp"
#include "iaofc/sim/robot.hpp"
#include "iaofc/sim/sensors.hpp"
#include "iaofc/sim/world.hpp"
