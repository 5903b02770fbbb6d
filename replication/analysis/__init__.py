"""Analysis of finished runs: aggregation into parquet tables, statistics, Table 1, the claims and the
learning curves. Reads run files only; never imports torch (nor ``learn``): a test keeps it so.
"""
