# How the evaluation runs (not what it measures).
resume: false        # skip episodes already in episodes.jsonl of the run directory
executor: serial     # serial | process | ray
workers: 1           # processes (or Ray CPUs); ignored by the serial executor
ray_address: null    # ray: `auto` joins a running cluster; null starts a local one
concurrency: 1       # serial executor: episodes of a scene in flight at once (threads)
shard: 0             # run the slice episodes[shard::num_shards]
num_shards: 1
progress: true       # show a progress bar
step_logs: true      # write steps/<episode id>.jsonl per episode
viz: failures        # none | failures | all: top-down pictures in episodes/ (needs step_logs)
