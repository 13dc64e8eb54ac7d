#pragma once
// The run folder: log, one CSV row per stable state, JSON summary, snapshots, plots.
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>
#include <softgrains/io/snapshot_writer.h>

#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace softgrains
{
/// "\n  MPI: N processes x T threads each" under MPI, empty for one process: the log's record of
/// how the run was spread (summary.json has `processes` and `threads`).
std::string mpi_log_line();

class BinaryOut;
class BinaryIn;

/// A number for CSV: printf's %.<digits>g (17: round trip), 0 for -0, "" when not finite.
std::string csv_number(double x, int digits = 10);
/// "Subsection/Name = value" of every "set" line of a fingerprint (summary.json "settings").
std::vector<std::string> fingerprint_settings(const std::string &fingerprint);

/// Owns the run folder. The CSV and the JSON summary are rewritten atomically after every
/// stable state (an interrupted run keeps every state recorded so far); the log is appended
/// and flushed line by line.
class RunOutput
{
public:
  /// resume: the folder holds an interrupted run; the log is continued, not started over.
  explicit RunOutput(const RunParameters &p, bool resume = false);
  ~RunOutput();
  /// Everything written here goes to the terminal and to <dir>/log.
  std::ostream &log() { return *log_; }
  void          record(const StableState &state, const Scene &scene, const MoreauJean &stepper);
  /// Calibration driver: one row per increment (calibration.csv), snapshot.
  void record(const CalibrationState &state, const Scene &scene, const MoreauJean &stepper);
  /// Calibration: final CSV (with K_p), JSON with the Eq. 5 fit, plot.
  void finish(const std::vector<CalibrationState> &states, const Scene &scene, const MoreauJean &stepper, double wall_time);
  /// Compaction: final CSV and JSON (with K, timings, totals) and plots.
  void finish(const std::vector<StableState> &states, const Scene &scene, const MoreauJean &stepper, double wall_time);
  const std::string &directory() const { return dir_; }
  /// A snapshot of the scene now (with Output/Snapshots = true; else nothing). For protocols
  /// that write their own tables (dynamics).
  void snapshot(const Scene &scene, const MoreauJean &stepper);
  /// <dir>/name, written atomically.
  void write(const std::string &name, const std::string &text);
  /// Runs scripts/<script> on the run folder (with Output/Plots = true); `outputs` for the log.
  void plot(const char *script, const char *outputs);
  /// Checkpoint: the snapshot list (the recorded states come back through the driver's
  /// progress, restore_states()).
  void save_state(BinaryOut &out) const;
  void load_state(BinaryIn &in);
  void restore_states(const std::vector<StableState> &states) { states_ = states; }
  /// Wall time of the run's rigid preparation (summary.json, wall_time.preparation); kept in
  /// the checkpoint. Not set when the run read a stored preparation it did not make.
  void set_preparation_seconds(double seconds) { preparation_seconds_ = seconds; }

private:
  std::string csv() const;
  std::string json(const Scene &scene, const MoreauJean &stepper, double wall_time, bool final) const;

  const RunParameters            &p_;
  std::string                     dir_;
  std::ofstream                   log_file_;
  std::unique_ptr<std::streambuf> tee_;
  std::unique_ptr<std::ostream>   log_;
  std::unique_ptr<SnapshotWriter> snapshots_;
  std::vector<StableState>        states_;
  std::vector<CalibrationState>   calibration_;
  double                          output_seconds_ = 0.; ///< writing CSV, JSON, snapshots
  double                          preparation_seconds_ = -1.; ///< < 0: not made by this run
  std::string calibration_csv() const;
  std::string calibration_json(const Scene &scene, const MoreauJean &stepper, double wall_time, bool final) const;
  /// The log's warning when the detection may have missed contacts (DetectionDiagnostics).
  void        warn_detection(const MoreauJean &stepper);
  /// The files of one recorded state: CSV and JSON (atomically), snapshot if asked for.
  void        write_state(const char *csv_name, const std::string &csv_text, const std::string &json_text,
                          const Scene &scene, const MoreauJean &stepper);
};
} // namespace softgrains
