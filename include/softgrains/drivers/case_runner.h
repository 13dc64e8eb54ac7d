#pragma once
// From parameters to a finished run: builds the scene the .prm describes and runs its protocol.
#include <softgrains/io/parameters.h>
#include <softgrains/scene/sample_generation.h>
#include <softgrains/scene/scene.h>

#include <ostream>

namespace softgrains
{
/// The grains of a sample (rigid or deformable as the parameters say) added to s, with the
/// material table and gravity: materials from the sample (a positions file's column) or
/// assigned by number fractions (deterministic for the seed). Returns each grain's material.
std::vector<unsigned> add_grains(const RunParameters &p, const DiskSample &sample, Scene &s);
/// The sample's initial velocities (if it has any) given to the grains of s (after finalize()):
/// a rigid disk its (v_x, v_y, omega), a deformable grain the rigid motion they describe.
void apply_initial_velocities(const RunParameters &p, const DiskSample &sample, Scene &s);
/// Sample (deposited or read), materials assigned by number fractions (deterministic for the
/// seed), the four walls of the box pressure-driven (compaction), gravity, initial velocities.
Scene build_scene(const RunParameters &p);
/// The same for a given sample (centres, radii, box).
Scene build_scene(const RunParameters &p, const DiskSample &sample);
/// The sample the parameters describe: deposited, or read from the positions file.
DiskSample initial_sample(const RunParameters &p);
/// Compaction/Preparation = rigid: the sample compacted as rigid disks to the first pressure
/// level until stable; returns their positions in a box [0, W] x [0, H] of the final walls.
/// With a checkpoint file, the preparation writes its own checkpoint there as the compaction
/// does (Checkpoint interval; on SIGINT/SIGTERM, then Interrupted), and with resume it
/// continues from that file when it exists: minutes of rigid steps are not lost to a batch
/// system's time limit. The file carries preparation_fingerprint(), not the whole case's.
/// `seconds` receives its wall time (with the processes before a resume).
DiskSample prepare_rigid(const RunParameters &p, const DiskSample &sample, std::ostream &log,
                         const std::string &checkpoint_file = {}, bool resume = false, double *seconds = nullptr);
/// The part of a case's fingerprint that the rigid preparation depends on: a stored preparation
/// is read back by any case whose preparation fingerprint is the same (e.g. another Poisson
/// ratio). It leaves out what rigid disks never read (each component's list: the deformable
/// grains' material and Newton loop, the mass scaling of the deformable levels, the pair solve of
/// node contacts) and the analysis the preparation switches off.
std::string preparation_fingerprint(const std::string &fingerprint);
/// The scene a compaction run starts from: build_scene, after the rigid preparation if the
/// parameters ask for it.
Scene prepared_scene(const RunParameters &p, const DiskSample &sample, std::ostream &log);

/// Runs the case's protocol (p.protocol, protocols/protocol.h) on `Threads` threads and writes
/// the run folder. Returns 0 on success. Compaction runs write <dir>/checkpoint
/// (io/checkpoint.h); with resume, a run whose folder holds one continues from it (and starts
/// from the beginning when there is none). Throws Interrupted after the checkpoint a
/// SIGINT/SIGTERM asked for.
int run_case(const RunParameters &p, bool resume = false);
} // namespace softgrains
