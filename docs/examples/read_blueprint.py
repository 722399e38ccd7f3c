"""Reads the viewer layout (blueprint) sent with a Hydrotwin recording (rerun-sdk 0.36).

    python read_blueprint.py run.rrd

Prints one JSON object: the blueprints in the file, the viewport's
settings (automatic views and layout) and the layout as a tree of
containers (kind, name, shares) and views (class, name, origin, contents),
and the entity paths of the recording itself.
"""

import json
import sys
import uuid

from rerun.experimental import RrdReader

# rerun.blueprint.components.ContainerKind
CONTAINER_KINDS = {1: "tabs", 2: "horizontal", 3: "vertical", 4: "grid"}


def last_values(chunks):
    """Entity path -> {component: its last value}, over the chunks of a store."""
    entities = {}
    for chunk in chunks:
        batch = chunk.to_record_batch()
        values = entities.setdefault(str(chunk.entity_path).lstrip("/"), {})
        for i, field in enumerate(batch.schema):
            if ":" in field.name:
                cells = [c for c in batch.column(i).to_pylist() if c is not None]
                if cells:
                    values[field.name] = cells[-1]
    return entities


def single(cell):
    """The one value of a cell (a list of one), or None."""
    return cell[0] if cell else None


def node(path, entities):
    """The container or view at blueprint path `path`, with its children."""
    values = entities.get(path, {})
    if path.startswith("container/"):
        return {
            "container": CONTAINER_KINDS.get(single(values.get("ContainerBlueprint:container_kind"))),
            "name": single(values.get("ContainerBlueprint:display_name")),
            "column_shares": values.get("ContainerBlueprint:col_shares"),
            "row_shares": values.get("ContainerBlueprint:row_shares"),
            "contents": [node(child.lstrip("/"), entities) for child in values.get("ContainerBlueprint:contents", [])],
        }
    contents = entities.get(path + "/ViewContents", {}).get("ViewContents:query", [])
    return {
        "view": single(values.get("ViewBlueprint:class_identifier")),
        "name": single(values.get("ViewBlueprint:display_name")),
        "origin": single(values.get("ViewBlueprint:space_origin")),
        "contents": contents,
    }


def main(path):
    reader = RrdReader(path)
    blueprints = reader.blueprints()
    layout = None
    viewport = {}
    if blueprints:
        entities = last_values(reader.store(store=blueprints[0]).stream().to_chunks())
        viewport = entities.get("viewport", {})
        root = single(viewport.get("ViewportBlueprint:root_container"))
        if root is not None:
            layout = node(f"container/{uuid.UUID(bytes=bytes(root))}", entities)
    recording = reader.recordings()[0]
    paths = sorted({str(c.entity_path).lstrip("/") for c in reader.store(store=recording).stream().to_chunks()})
    print(json.dumps({
        "blueprints": len(blueprints),
        "auto_views": single(viewport.get("ViewportBlueprint:auto_views")),
        "auto_layout": single(viewport.get("ViewportBlueprint:auto_layout")),
        "layout": layout,
        "recording_entities": paths,
    }))


if __name__ == "__main__":
    main(sys.argv[1])
