#pragma once
/// @file
/// The variant a command flies: `--variant`, or the spec's only variant.

#include <optional>
#include <string>

#include "campaigns/campaign_spec.h"
#include "cli/command_line.h"

namespace ridgeline::cli {

/// The variant named by `requested`, or the only variant when `requested` is
/// empty. @throws UsageError when the spec has several and none is named
/// (`command` names the command in the message), or the name is unknown
/// (the message lists the spec's variants).
inline const campaigns::VariantSpec& ChooseVariant(const campaigns::CampaignSpec& spec,
                                                   const std::optional<std::string>& requested,
                                                   const std::string& command) {
  std::string chosen;
  if (requested) {
    chosen = *requested;
  } else if (spec.variants.size() == 1) {
    chosen = spec.variants[0].name;
  } else {
    throw UsageError(command + " needs --variant (one of the spec's variants)");
  }
  const campaigns::VariantSpec* variant = spec.FindVariant(chosen);
  if (variant == nullptr) {
    std::string names;
    for (const auto& v : spec.variants) names += (names.empty() ? "" : ", ") + v.name;
    throw UsageError("unknown variant \"" + chosen + "\" (the spec has: " + names + ")");
  }
  return *variant;
}

}  // namespace ridgeline::cli
