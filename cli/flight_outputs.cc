#include "cli/flight_outputs.h"

#include <filesystem>

#include "campaigns/version.h"
#include "cli/output_guard.h"

namespace ridgeline::cli {
namespace {

constexpr std::size_t kBlockBytes = std::size_t{1} << 20;

}  // namespace

StreamedOutputFile::Buffer::Buffer(campaigns::AtomicFileWriter& file) : file_(file) { block_.reserve(kBlockBytes); }

void StreamedOutputFile::Buffer::Drain() {
  file_.Write(block_);
  block_.clear();
}

StreamedOutputFile::Buffer::int_type StreamedOutputFile::Buffer::overflow(int_type character) {
  if (traits_type::eq_int_type(character, traits_type::eof())) return traits_type::not_eof(character);
  block_.push_back(traits_type::to_char_type(character));
  if (block_.size() >= kBlockBytes) Drain();
  return character;
}

int StreamedOutputFile::Buffer::sync() {
  Drain();
  return 0;
}

StreamedOutputFile::StreamedOutputFile(const std::string& path) : file_(path), buffer_(file_), stream_(&buffer_) {
  stream_.exceptions(std::ios::badbit);
}

void StreamedOutputFile::Commit() {
  buffer_.Drain();
  file_.Commit();
}

std::string FlightOutputs::Problem(const std::optional<std::string>& trace_path,
                                   const std::optional<std::string>& ulog_path, bool force) {
  for (const std::optional<std::string>& path : {trace_path, ulog_path}) {
    if (!path) continue;
    if (std::string problem = ExistingFileProblem(*path, force); !problem.empty()) return problem;
  }
  if (trace_path && ulog_path &&
      std::filesystem::absolute(*trace_path).lexically_normal() ==
          std::filesystem::absolute(*ulog_path).lexically_normal()) {
    return *trace_path + ": given for both --trace and --ulog";
  }
  return "";
}

FlightOutputs::FlightOutputs(const std::optional<std::string>& trace_path, const std::optional<std::string>& ulog_path,
                             const std::vector<std::pair<std::string, std::string>>& ulog_info) {
  if (trace_path) {
    trace_file_ = std::make_unique<StreamedOutputFile>(*trace_path);
    trace_sink_ = std::make_unique<sim::TraceCsvSink>(trace_file_->stream());
    sinks_.push_back(trace_sink_.get());
  }
  if (ulog_path) {
    ulog_file_ = std::make_unique<StreamedOutputFile>(*ulog_path);
    ulog_sink_ = std::make_unique<sim::FlightUlogSink>(ulog_file_->stream(), ulog_info);
    sinks_.push_back(ulog_sink_.get());
  }
  fan_out_ = sim::FlightStepSinks(sinks_);
}

void FlightOutputs::Commit() {
  if (trace_file_) trace_file_->Commit();
  if (ulog_file_) ulog_file_->Commit();
}

std::vector<std::pair<std::string, std::string>> FlightUlogInfo(const std::string& variant) {
  return {
      {"ver_sw", campaigns::kGitRevision}, {"ridgeline_version", campaigns::kVersion}, {"ridgeline_variant", variant}};
}

}  // namespace ridgeline::cli
