#pragma once
// From parameters to a finished run: builds the scene the .prm describes and runs its driver.
#include <softgrains/io/parameters.h>
#include <softgrains/scene/scene.h>

namespace softgrains
{
/// Sample (deposited or read), materials assigned by number fractions (deterministic for the
/// seed), the four walls of the box, gravity.
Scene build_scene(const RunParameters &p);

/// Runs the driver and writes the run folder. Returns 0 on success.
int run_case(const RunParameters &p);
} // namespace softgrains
