# A variant that changes one gain: mappings merge key by key, so only k1 of the outer loop changes.
base: ../../scenarios/chapter3/section_3_4_hover.yaml
name: section-3.4-hover-k1-0.7
components:
  outer:
    parameters: {k1: [0.7, 0.7, 0.7]}
