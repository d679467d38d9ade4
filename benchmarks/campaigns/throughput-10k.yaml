# 10,000 small scenes for measuring campaign throughput per executor (README, docs/campaigns.md):
#   comcore campaign benchmarks/campaigns/throughput-10k.yaml -o /tmp/tp-serial --executor serial
#   comcore campaign benchmarks/campaigns/throughput-10k.yaml -o /tmp/tp-process --executor process
#   comcore campaign benchmarks/campaigns/throughput-10k.yaml -o /tmp/tp-dask --executor dask
name: throughput-10k
families:
  - name: transit-7
    count: 10000
    grid: {width: 7, height: 7, cell_size: 10}
    vessels: [2, 4]
    traffic: transit
    seed: 1
steps: [solve, check]
chunk_size: 500
