# How the evaluation runs (not what it measures).
resume: false        # skip episodes already in episodes.jsonl of the run directory
executor: serial     # serial | process (eval.workers processes)
workers: 1           # processes; ignored by the serial executor
shard: 0             # run the slice episodes[shard::num_shards]
num_shards: 1
progress: true       # show a progress bar
step_logs: true      # write steps/<episode id>.jsonl per episode
