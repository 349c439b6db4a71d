# Breakpoints and values written as text (scenario/table_files.hpp), every form the reader takes.
format: rocket6-tables-v1
header:
  source_file: hand.asc
tables:
  - name: cube
    value_unit: "-"
    axes:
      - {name: x_m, unit: m, breakpoints: 0 1}
      - {name: y_m, unit: m, breakpoints: "0 1"}
      - {name: z_m, unit: m, breakpoints: [0, 1]}
    values: |   # one line per (x, y)
      0 4       # x 0, y 0
      2 6

      1   5     # x 1, y 0
      3 7
  - name: plane
    value_unit: "-"
    axes:
      - {name: mach, unit: "-", breakpoints: 0.05 1.05 25}
      - {name: alpha_deg, unit: deg, breakpoints: 0 10}
    values: |-
      0 0.5
      0 0.6
      0 0.4
  - name: line
    value_unit: m/s
    axes:
      - name: alt_m
        unit: m
        breakpoints: 0 10 10 20
    values: 0 1 5 7   # a comment
