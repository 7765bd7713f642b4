# Filled by the rbpf_slam issue.
