// Everything of the fuzzy engine in one include.
#pragma once
#include "iaofc/fuzzy/batch_evaluator.hpp"
#include "iaofc/fuzzy/fis_format.hpp"
#include "iaofc/fuzzy/fuzzy_system.hpp"
#include "iaofc/fuzzy/membership.hpp"
#include "iaofc/fuzzy/presets.hpp"
#include "iaofc/fuzzy/rule.hpp"
#include "iaofc/fuzzy/type_reducer.hpp"
#include "iaofc/fuzzy/variable.hpp"
