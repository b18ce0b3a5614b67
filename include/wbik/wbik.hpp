#pragma once
// Everything in wbik, for users who do not want to pick headers one by one.

#include "wbik/data.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/task.hpp"
#include "wbik/task_set.hpp"
#include "wbik/urdf.hpp"
