#pragma once
/// @file
/// The --trace (CSV) and --ulog (PX4 ULog) files of a command that flies one
/// flight, streamed to their files as the flight steps (sim/flight_step_sink.h)
/// so a long flight's trace is never held in memory. Each file is written to
/// a temporary next to its path and renamed over it by Commit; without
/// Commit (an error, an exception) neither path is touched.

#include <memory>
#include <optional>
#include <ostream>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

#include "campaigns/atomic_file.h"
#include "sim/flight_step_sink.h"
#include "sim/flight_ulog.h"

namespace ridgeline::cli {

/// An output file written as it is produced, in 1 MiB blocks.
class StreamedOutputFile {
 public:
  /// @throws std::runtime_error naming `path` if its temporary cannot be created.
  explicit StreamedOutputFile(const std::string& path);
  std::ostream& stream() { return stream_; }
  /// @throws std::runtime_error on a write, flush or rename error.
  void Commit();

 private:
  class Buffer : public std::streambuf {
   public:
    explicit Buffer(campaigns::AtomicFileWriter& file);
    void Drain();

   protected:
    int_type overflow(int_type character) override;
    int sync() override;

   private:
    campaigns::AtomicFileWriter& file_;
    std::string block_;
  };
  campaigns::AtomicFileWriter file_;
  Buffer buffer_;
  std::ostream stream_;
};

/// The optional --trace and --ulog outputs of one flight.
class FlightOutputs {
 public:
  /// "" when the outputs may be written, else the message to print: a path
  /// exists (without `force`) or is a directory, or both name the same file.
  static std::string Problem(const std::optional<std::string>& trace_path, const std::optional<std::string>& ulog_path,
                             bool force);
  /// Opens the files given; `ulog_info` are the ULog's extra 'I' messages.
  /// @throws std::runtime_error if a file cannot be created.
  FlightOutputs(const std::optional<std::string>& trace_path, const std::optional<std::string>& ulog_path,
                const std::vector<std::pair<std::string, std::string>>& ulog_info);
  /// The sink to fly with (FlightOptions::step_sink); null when no output was asked for.
  sim::FlightStepSink* sink() { return sinks_.empty() ? nullptr : &fan_out_; }
  /// @throws std::runtime_error on a write, flush or rename error.
  void Commit();

 private:
  std::unique_ptr<StreamedOutputFile> trace_file_;
  std::unique_ptr<StreamedOutputFile> ulog_file_;
  std::unique_ptr<sim::TraceCsvSink> trace_sink_;
  std::unique_ptr<sim::FlightUlogSink> ulog_sink_;
  std::vector<sim::FlightStepSink*> sinks_;
  sim::FlightStepSinks fan_out_{{}};
};

/// The ULog 'I' messages of a flight of `variant`: ver_sw (the git
/// revision), the Ridgeline version and the variant.
std::vector<std::pair<std::string, std::string>> FlightUlogInfo(const std::string& variant);

}  // namespace ridgeline::cli
