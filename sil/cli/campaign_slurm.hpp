#pragma once
// sftc-sil campaign --slurm: the shards of a campaign as one Slurm job array (README "Campaigns").
#include "campaign/plan.hpp"
#include "commands.hpp"

namespace sftc::sil {

/// Build the plan the options describe (campaign file or shorthand flags); prints the error and
/// returns 2 on bad input.
int build_campaign_plan(const CampaignOptions& options, Plan& plan);

/// Write the sbatch script into DIR/slurm/, and unless --emit-only submit it, wait for every
/// array task, report failed tasks with exit code and log path, merge and report.
int slurm_campaign(const CampaignOptions& options, const Plan& plan);

/// campaign merge with the report's timing line given.
int campaign_merge_command_timed(const CampaignMergeOptions& options, const std::string& timing);

}  // namespace sftc::sil
