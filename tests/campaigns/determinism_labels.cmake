# Included by ctest after the discovered GoogleTest tests (tests/CMakeLists.txt,
# TEST_INCLUDE_FILES): labels the determinism suite, `ctest -L determinism`
# (docs/reliability.md, "Checks in CI"). Results must not change with the
# thread count, the shard split, repetition or a kill and resume.
set(ridgeline_determinism_tests
  CampaignEngineTest.SameFilesForOneTwoAndEightThreads
  CampaignEngineTest.ShardSplitsOfOneThreeAndSevenMergeToTheUnshardedRun
  CampaignEngineTest.ShardIndexFromSlurmEnvironmentSelectsTheSameSubsetAsTheFlag
  CampaignEngineTest.GivenRunKilledThenInterruptedWhenResumedThenFilesEqualAnUninterruptedRun
  CampaignEngineTest.GivenACorruptRecordWhenResumedThenItIsFlownAgainAndTheRunEqualsTheReference
  RidgelineCliTest.RunWritesOneRecordPerFlightAndSummaryIdenticalForOneAndTwoThreads
  DeterminismTest.RepeatedRunsAndATwoShardSplitGiveOneResultsHash)
set_tests_properties(${ridgeline_determinism_tests} PROPERTIES LABELS determinism)
