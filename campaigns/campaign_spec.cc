#include "campaigns/campaign_spec.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "campaigns/spec_json.h"
#include "results/json_input.h"
#include "results/safe_name.h"
#include "sim/world_extent.h"

namespace ridgeline::campaigns {
namespace {

/// "" or why `name` is no safe file name, for a message at a JSON path.
std::string NameProblem(const std::string& name) {
  const std::string problem = results::UnsafeNameProblem(name);
  return problem.empty() ? ""
                         : "expected a name of 1-64 characters of [A-Za-z0-9_.-] (it names a directory), found " +
                               results::ShortenForMessage(
                                   nlohmann::json(name).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace)) +
                               ", which " + problem;
}

/// Parses and validates a scenario object; problems go to `diagnostics` under `path`.
sim::ScenarioSpec ParseScenario(const nlohmann::json& node, const std::string& path, SpecDiagnostics* diagnostics) {
  sim::ScenarioSpec scenario;
  const std::size_t problems_before = diagnostics->messages().size();
  ReadJson(node, path, diagnostics, scenario);
  // Range checks only make sense once every field parsed.
  if (diagnostics->messages().size() == problems_before) diagnostics->AddAll(path, scenario.Validate());
  return scenario;
}

bool SameJsonKind(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) return true;
  return a.type() == b.type();
}

/// "gnc.height.controller" -> "/gnc/height/controller".
nlohmann::json::json_pointer ToPointer(const std::string& dotted) {
  std::string pointer;
  std::stringstream stream(dotted);
  std::string part;
  while (std::getline(stream, part, '.')) pointer += "/" + part;
  return nlohmann::json::json_pointer(pointer);
}

/// True when the dotted scenario path names a file (ScenarioFileFields).
bool IsFileField(const std::string& dotted) {
  std::string pointer;
  for (const char c : dotted) pointer += c == '.' ? '/' : c;
  pointer = "/" + pointer;
  const std::vector<std::string>& fields = ScenarioFileFields();
  return std::find(fields.begin(), fields.end(), pointer) != fields.end();
}

/// Reads and hashes every file `spec` names, then decodes each distinct
/// world's files on its corridor; problems go to `diagnostics` (and throw).
void ReadInputFiles(const nlohmann::json& document, const std::string& base_directory, CampaignSpec* spec,
                    SpecDiagnostics* diagnostics) {
  std::set<std::string> seen;
  auto add = [&](const std::string& path, const std::string& json_path) {
    if (path.empty() || !seen.insert(path).second) return;
    InputFile input = ReadInputFile(path, json_path, diagnostics);
    if (!input.content_hash.empty()) spec->inputs.push_back(std::move(input));
  };
  for (const std::string& field : ScenarioFileFields()) {
    const nlohmann::json::json_pointer pointer(field);
    if (spec->scenario_json.contains(pointer) && spec->scenario_json[pointer].is_string()) {
      add(spec->scenario_json[pointer].get<std::string>(), "/scenario" + field);
    }
  }
  for (const VariantSpec& variant : spec->variants) {
    for (const auto& [dotted, value] : variant.overrides.items()) {
      if (IsFileField(dotted) && value.is_string())
        add(value.get<std::string>(), "/variants/" + variant.name + "/" + dotted);
    }
  }
  const nlohmann::json* written = document.contains("dispersions") ? &document["dispersions"] : nullptr;
  for (const DispersionSpec& dispersion : spec->dispersions) {
    const std::string path = "/dispersions/" + dispersion.path;
    if (IsFileField(dispersion.path)) {
      for (std::size_t i = 0; i < dispersion.values.size(); ++i) {
        if (dispersion.values[i].is_string()) {
          add(dispersion.values[i].get<std::string>(), path + "/values/" + std::to_string(i));
        }
      }
    }
    // A csv dispersion read from its file (a manifest inlines the rows instead).
    const bool inlined = written != nullptr && written->contains(dispersion.path) &&
                         (*written)[dispersion.path].is_object() && (*written)[dispersion.path].contains("values");
    if (dispersion.kind == DispersionKind::kCsv && !dispersion.file.empty() && !inlined) {
      add(ResolveInputPath(dispersion.file, base_directory), path + "/file");
    }
  }
  ThrowIfAny(*diagnostics);
  std::set<std::string> checked;
  for (const VariantSpec& variant : spec->variants) {
    const nlohmann::json& world_json = variant.scenario_json["world"];
    const std::optional<world::BuildRegion> region = sim::MissionBuildRegion(variant.scenario);
    if (!checked.insert(world_json.dump() + (region ? variant.scenario_json["mission"].dump() : "")).second) continue;
    const bool base = world_json == spec->scenario_json["world"];
    CheckWorldFiles(variant.scenario.world, base ? "/scenario/world" : "/variants/" + variant.name + " /scenario/world",
                    diagnostics, region ? &*region : nullptr);
  }
  ThrowIfAny(*diagnostics);
}

/// Reads "design" into `spec` and checks it against the dispersions,
/// correlations and flight count; problems at "/design", "/flights" or
/// "/correlations".
void CheckDesign(const nlohmann::json& document, CampaignSpec* spec, SpecDiagnostics* diagnostics) {
  const nlohmann::json& node = document["design"];
  const auto design = node.is_string() ? ParseEnum<SamplingDesign>(node.get<std::string>()) : std::nullopt;
  if (!design) {
    diagnostics->Add("/design", "expected one of " + EnumNameList<SamplingDesign>() + ", found " + DescribeJson(node));
    return;
  }
  spec->design = *design;
  if (spec->design == SamplingDesign::kRandom) return;
  const auto d = static_cast<int>(DesignFactors(spec->dispersions).size());
  const std::string design_name(EnumName(spec->design));
  if (d == 0) {
    diagnostics->Add("/design", "design " + design_name +
                                    " needs at least one random dispersion (a csv one with pick \"flight\" is none)");
    return;
  }
  const int max_factors = spec->design == SamplingDesign::kSobol      ? kMaxSobolDimensions
                          : spec->design == SamplingDesign::kSaltelli ? kMaxSobolDimensions / 2
                                                                      : d;
  if (d > max_factors) {
    diagnostics->Add("/design", "design " + design_name + " places at most " + std::to_string(max_factors) +
                                    " dispersions, found " + std::to_string(d));
  }
  const bool sensitivity = spec->design == SamplingDesign::kSaltelli || spec->design == SamplingDesign::kMorris;
  if (sensitivity && !spec->correlations.empty()) {
    diagnostics->Add("/correlations", "design " + design_name +
                                          " needs independent dispersions (Sobol indices and elementary effects "
                                          "are defined for independent factors); remove the correlation groups");
  }
  const int block = spec->design == SamplingDesign::kSaltelli ? SaltelliBlock(d)
                    : spec->design == SamplingDesign::kMorris ? MorrisBlock(d)
                                                              : 1;
  if (spec->flights > 0 && spec->flights % block != 0) {
    diagnostics->Add("/flights", "design " + design_name + " over " + std::to_string(d) +
                                     " dispersions flies blocks of " + std::to_string(block) +
                                     " flights; expected a multiple of " + std::to_string(block) + ", found " +
                                     std::to_string(spec->flights));
  }
}

}  // namespace

const VariantSpec* CampaignSpec::FindVariant(const std::string& variant_name) const {
  for (const VariantSpec& variant : variants) {
    if (variant.name == variant_name) return &variant;
  }
  return nullptr;
}

nlohmann::json CampaignSpec::ToResolvedJson() const {
  nlohmann::json document;
  document["name"] = name;
  document["seed"] = seed;
  document["flights"] = flights;
  document["scenario"] = scenario_json;
  nlohmann::json variant_json = nlohmann::json::object();
  for (const VariantSpec& variant : variants) variant_json[variant.name] = variant.overrides;
  document["variants"] = variant_json;
  nlohmann::json dispersion_json = nlohmann::json::object();
  for (const DispersionSpec& dispersion : dispersions) dispersion_json[dispersion.path] = DispersionToJson(dispersion);
  document["dispersions"] = dispersion_json;
  if (!correlations.empty()) {
    nlohmann::json groups = nlohmann::json::array();
    for (const CorrelationGroup& group : correlations) groups.push_back(CorrelationToJson(group));
    document["correlations"] = groups;
  }
  if (!gates.is_null()) document["gates"] = gates;
  if (design != SamplingDesign::kRandom) document["design"] = EnumName(design);
  return document;
}

CampaignSpec ParseCampaignSpec(const nlohmann::json& document, const std::string& source) {
  SpecDiagnostics diagnostics(source);
  CampaignSpec spec;
  spec.source = source;
  if (!document.is_object()) {
    diagnostics.Add("", "expected a JSON object, found " + DescribeJson(document));
    ThrowIfAny(diagnostics);
  }
  static const std::set<std::string> kKnown = {"name",        "seed",        "flights", "scenario",     "variants",
                                               "description", "dispersions", "gates",   "correlations", "design"};
  for (const auto& [key, unused] : document.items()) {
    if (!kKnown.contains(key)) {
      diagnostics.Add("/" + key,
                      "unknown field (expected one of: correlations, description, design, dispersions, flights, gates, "
                      "name, scenario, seed, variants)");
    }
  }
  auto required = [&](const char* key) -> const nlohmann::json* {
    const auto found = document.find(key);
    if (found == document.end()) {
      diagnostics.Add(std::string("/") + key, "missing required field");
      return nullptr;
    }
    return &*found;
  };
  if (const auto* node = required("name")) {
    ReadJson(*node, "/name", &diagnostics, spec.name);
    if (node->is_string() && !NameProblem(spec.name).empty()) diagnostics.Add("/name", NameProblem(spec.name));
  }
  if (const auto* node = required("seed")) ReadJson(*node, "/seed", &diagnostics, spec.seed);
  if (const auto* node = required("flights")) {
    if (!node->is_number_integer() || node->get<long long>() < 1 ||
        node->get<long long>() > CampaignSpec::kMaxFlights) {
      diagnostics.Add("/flights", "expected an integer in [1, " + std::to_string(CampaignSpec::kMaxFlights) +
                                      "], found " + DescribeJson(*node));
    } else {
      spec.flights = node->get<int>();
    }
  }
  if (const auto* description = document.contains("description") ? &document["description"] : nullptr) {
    if (!description->is_string())
      diagnostics.Add("/description", "expected a string, found " + DescribeJson(*description));
  }
  // Gates are kept raw here and parsed and validated by results/gates.h.
  if (document.contains("gates")) spec.gates = document["gates"];
  const nlohmann::json* scenario_node = required("scenario");
  if (scenario_node == nullptr) ThrowIfAny(diagnostics);  // required() recorded the problem: this throws
  // ThrowIfAny above always throws for a null node (cppcheck cannot see it).
  // cppcheck-suppress nullPointerRedundantCheck
  const sim::ScenarioSpec base = ParseScenario(*scenario_node, "/scenario", &diagnostics);
  ThrowIfAny(diagnostics);
  spec.scenario_json = ToJson(base);
  std::string base_directory = std::filesystem::path(source).parent_path().string();
  if (base_directory.empty()) base_directory = ".";
  ResolveScenarioFiles(&spec.scenario_json, base_directory);
  nlohmann::json all_fields = ToJsonWithDefaults(base);
  ResolveScenarioFiles(&all_fields, base_directory);
  if (document.contains("dispersions")) {
    spec.dispersions = ParseDispersions(document["dispersions"], all_fields, base_directory, &diagnostics);
    for (DispersionSpec& dispersion : spec.dispersions) {
      if (!IsFileField(dispersion.path)) continue;
      for (nlohmann::json& value : dispersion.values) {
        if (value.is_string()) value = ResolveInputPath(value.get<std::string>(), base_directory);
      }
    }
  }
  if (document.contains("correlations")) {
    spec.correlations = ParseCorrelations(document["correlations"], spec.dispersions, &diagnostics);
  }
  if (document.contains("design")) CheckDesign(document, &spec, &diagnostics);

  nlohmann::json variants = nlohmann::json::object();
  if (document.contains("variants")) {
    variants = document["variants"];
    if (!variants.is_object() || variants.empty()) {
      diagnostics.Add("/variants", "expected a non-empty object of named overrides, found " + DescribeJson(variants));
      ThrowIfAny(diagnostics);
    }
  } else {
    variants["baseline"] = nlohmann::json::object();
  }
  if (variants.size() > static_cast<std::size_t>(limits::kMaxVariants)) {
    diagnostics.Add("/variants", std::to_string(variants.size()) + " variants; the limit is " +
                                     std::to_string(limits::kMaxVariants) +
                                     " (limits::kMaxVariants, docs/campaign-spec.md#limits)");
    ThrowIfAny(diagnostics);
  }
  for (const auto& [variant_name, overrides] : variants.items()) {
    const std::string path = "/variants/" + variant_name;
    if (!NameProblem(variant_name).empty()) {
      std::string pointer = "/variants/";  // JSON-pointer escaped; control bytes shown as '?'
      for (const char c : variant_name) {
        pointer += c == '~'                               ? std::string("~0")
                   : c == '/'                             ? std::string("~1")
                   : static_cast<unsigned char>(c) < 0x20 ? std::string("?")
                                                          : std::string(1, c);
      }
      diagnostics.Add(pointer, NameProblem(variant_name));
      continue;
    }
    if (!overrides.is_object()) {
      diagnostics.Add(path, "expected an object of \"dotted.path\": value overrides, found " + DescribeJson(overrides));
      continue;
    }
    VariantSpec variant;
    variant.name = variant_name;
    variant.overrides = overrides;
    variant.scenario_json = spec.scenario_json;
    bool applied = true;
    for (const auto& [dotted, value] : overrides.items()) {
      const std::string override_path = path + "/" + dotted;
      nlohmann::json::json_pointer pointer;
      try {
        pointer = ToPointer(dotted);
      } catch (const nlohmann::json::exception&) {
        diagnostics.Add(override_path, "not a valid dotted scenario path");
        applied = false;
        continue;
      }
      bool dispersed = false;
      for (const DispersionSpec& dispersion : spec.dispersions) dispersed |= dispersion.path == dotted;
      if (dispersed) {
        diagnostics.Add(override_path, "this path is also dispersed (/dispersions/" + dotted +
                                           "); a variant may not override a dispersed value");
        applied = false;
        continue;
      }
      if (dotted.empty() || !ContainsPath(all_fields, pointer)) {
        diagnostics.Add(override_path, "unknown scenario path (no field /scenario" + pointer.to_string() + ")");
        applied = false;
        continue;
      }
      const nlohmann::json& current = all_fields[pointer];
      if (!SameJsonKind(current, value)) {
        diagnostics.Add(override_path,
                        "expected the type of " + DescribeJson(current) + ", found " + DescribeJson(value));
        applied = false;
        continue;
      }
      if (IsFileField(dotted) && value.is_string()) {
        variant.overrides[dotted] = ResolveInputPath(value.get<std::string>(), base_directory);
      }
      variant.scenario_json[pointer] = variant.overrides[dotted];
    }
    if (!applied) continue;
    SpecDiagnostics variant_diagnostics(source + " (variant \"" + variant_name + "\")");
    variant.scenario = ParseScenario(variant.scenario_json, "/scenario", &variant_diagnostics);
    for (const std::string& message : variant_diagnostics.messages()) {
      diagnostics.Add(path, "makes the scenario invalid: " + message);
    }
    spec.variants.push_back(std::move(variant));
  }
  ThrowIfAny(diagnostics);
  ReadInputFiles(document, base_directory, &spec, &diagnostics);
  return spec;
}

nlohmann::json DrawParameters(const CampaignSpec& spec, int index) {
  if (spec.design != SamplingDesign::kRandom) {
    const auto flight = static_cast<std::uint64_t>(index);
    return DispersionsAtCoordinates(
        spec.dispersions, spec.correlations,
        DesignCoordinates(spec.design, spec.seed, spec.flights, DesignFactors(spec.dispersions), flight), flight);
  }
  return DrawAllDispersions(spec.dispersions, spec.correlations, spec.seed, static_cast<std::uint64_t>(index));
}

FlightSetup PrepareFlight(const CampaignSpec& spec, const VariantSpec& variant, int index,
                          const nlohmann::json& parameters) {
  FlightSetup setup;
  setup.parameters = parameters;
  if (parameters.empty()) {
    setup.scenario_json = variant.scenario_json;
    setup.scenario = variant.scenario;
    return setup;
  }
  setup.scenario_json = variant.scenario_json;
  for (const auto& [dotted, value] : parameters.items()) setup.scenario_json[ToPointer(dotted)] = value;
  SpecDiagnostics diagnostics(spec.source + " (variant \"" + variant.name + "\", flight " + std::to_string(index) +
                              ")");
  setup.scenario = ParseScenario(setup.scenario_json, "/scenario", &diagnostics);
  setup.problems = diagnostics.messages();
  return setup;
}

CampaignSpec LoadCampaignSpec(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw SpecError({path + ": cannot open the file for reading"});
  std::error_code size_error;
  const auto bytes = std::filesystem::file_size(path, size_error);
  if (!size_error && bytes > static_cast<std::uintmax_t>(limits::kMaxSpecFileBytes)) {
    throw SpecError({path + ": size " + std::to_string(bytes) + " bytes; the limit is " +
                     std::to_string(limits::kMaxSpecFileBytes) +
                     " (limits::kMaxSpecFileBytes, docs/campaign-spec.md#limits)"});
  }
  nlohmann::json document;
  try {
    document = results::ParseJson(file);
  } catch (const results::JsonInputError& error) {
    throw SpecError({path + ": invalid JSON: " + error.what()});
  }
  return ParseCampaignSpec(document, path);
}

}  // namespace ridgeline::campaigns
