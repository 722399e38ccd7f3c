"""Reads a Hydrotwin recording (.rrd) with Rerun's dataframe API (rerun-sdk 0.36).

    python query_recording.py run.rrd [more.rrd ...]

Prints one JSON object per recording: its id (the run id for a service
run), name, properties, and per hot spot the output times and the
smallest and largest stress in MPa.
"""

import json
import sys

import rerun as rr


def first(cell):
    """The value of a one-value cell (a list per row), or None when empty."""
    if cell is None:
        return None
    values = list(cell)
    return values[0] if values else None


def main(paths):
    with rr.server.Server(datasets={"runs": paths}) as server:
        dataset = server.client().get_dataset("runs")
        segments = dataset.segment_table().to_pandas()
        stress = dataset.filter_contents("/stress/**").reader(index="time").to_pandas()
        for _, segment in segments.iterrows():
            run = segment["rerun_segment_id"]
            properties = {
                column.removeprefix("property:hydrotwin:"): first(segment[column])
                for column in segments.columns
                if column.startswith("property:hydrotwin:")
            }
            rows = stress[stress["rerun_segment_id"] == run]
            hot_spots = {}
            for column in rows.columns:
                if column.startswith("/stress/") and column.endswith(":Scalars:scalars"):
                    values = [v for v in (first(c) for c in rows[column]) if v is not None]
                    name = column.removeprefix("/stress/").removesuffix(":Scalars:scalars")
                    hot_spots[name] = {"samples": len(values), "min_mpa": min(values), "max_mpa": max(values)}
            print(json.dumps({
                "recording_id": run,
                "name": first(segment.get("property:RecordingInfo:name")),
                "properties": properties,
                "hot_spots": hot_spots,
            }))


if __name__ == "__main__":
    main(sys.argv[1:])
