# Movability ontology for the VLM reasoning stage (paper, section V). Its text is rendered into the
# prompt's {{ontology}} placeholder, so edit definitions and examples here rather than in the
# prompt files. Unknown keys are errors.

classes:
  immovable:
    definition: >-
      Fixed infrastructure that is mounted, anchored or built in and does not change its place
      during operation.
    examples: [shelf or rack, wall, charging station, conveyor, barrier, transfer station]
  movable:
    definition: >-
      Transportable objects without their own mobility: they stay where they were put until
      something carries them away.
    examples: [pallet standing on the floor, box, container]
  mobile:
    definition: >-
      Objects that move by themselves, stand on wheels, or sit on a mobile carrier.
    examples: [human, AMR, forklift, pallet jack, pallet on a pallet jack, tool cabinet on wheels]

# Further contextual properties. Each one adds a field to the requested JSON answer and schema, and
# the model must pick one of its values. None is active in the shipped file; an example:
#
#   properties:
#     - name: functional_state
#       description: Whether the object is currently being used in a process.
#       values: [in_use, idle, unknown]
properties: []
