# Split rendering: a part of a render (--crop, --sample-range) as a windowed EXR with its
# provenance, and `tripla merge` putting parts back together with their reports.
target_sources(tripla_core PRIVATE
    render_part.cpp
    merge_parts.cpp
    merged_report.cpp)
