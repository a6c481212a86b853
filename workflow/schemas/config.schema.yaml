$schema: "https://json-schema.org/draft/2020-12/schema"
description: damper_analysis pipeline configuration (config/config.yaml)
type: object
additionalProperties: false
properties:
  studies:
    type: array
    description: study files (case tables), relative to the working directory or the repository
    items: {type: string}
    minItems: 1
  engines:
    type: array
    description: engines by name (damper_analysis.engines.ENGINES; studies/pipeline.py checks the names)
    items: {type: string}
    minItems: 1
    uniqueItems: true
  skip_unavailable_engines:
    type: boolean
    default: false
  seeds:
    description: >-
      packing seeds (particles.seed) run for every case, or a plan that gives each case the
      seeds its question needs from a pilot's measured spread (studies/seeds.py)
    oneOf:
      - type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
      - type: object
        additionalProperties: false
        properties:
          pilot: {type: string, description: an earlier ensemble's runs table (runs.csv)}
          question: {type: string, enum: [equivalence, half_width]}
          measures:
            type: object
            description: measure -> relative margin (equivalence) or half-width (half_width)
            minProperties: 1
            additionalProperties: {type: number, exclusiveMinimum: 0}
          engines:
            type: array
            items: {type: string}
            minItems: 1
            maxItems: 2
          first: {type: integer, minimum: 0, description: the plan's seeds are first, first + 1, ...}
          min: {type: integer, minimum: 2}
          max: {type: integer, minimum: 2}
          reach: {type: number, minimum: 1, description: a measure needing more than reach x max seeds is out of reach}
          power: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5}
          level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        required: [pilot, measures]
  engine_seeds:
    type: object
    description: an engine runs only the first N of `seeds` (of each case's, under a plan; a slow engine on fewer seeds); default {}, every engine on every seed
    additionalProperties: {type: integer, minimum: 1}
    default: {}
  overrides:
    type: object
    description: scene overrides applied to every case (dotted keys allowed)
    default: {}
  engine_options:
    type: object
    description: keyword options of each engine adapter's run(), checked against its Engine.options when planning
    additionalProperties: {type: object}
    default: {}
  metrics:
    type: object
    additionalProperties: false
    properties:
      threshold:
        description: decay threshold as a fraction of the initial amplitude; null for config/metrics.yaml
        type: [number, "null"]
        exclusiveMinimum: 0
        exclusiveMaximum: 1
      measure:
        description: the headline decay measure (decay_time); null for config/metrics.yaml decay_measure
        type: ["null", string]
        enum: [null, crossing, fit, knee]
    default: {threshold: null, measure: null}
  calibration:
    type: object
    additionalProperties: false
    properties:
      enabled: {type: boolean}
      engine: {type: string}
      parameter: {type: string, description: dotted scene key of the one fitted parameter}
      bracket:
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 1
      tolerance: {type: number, exclusiveMinimum: 0}
      max_evaluations: {type: integer, minimum: 2}
      duration_factor:
        type: [number, "null"]
        minimum: 1
        description: calibration runs last at most this x the target decay time (null = the case's duration)
    required: [enabled]
    if: {properties: {enabled: {const: true}}}
    then: {required: [enabled, engine, parameter, bracket, seeds, tolerance, max_evaluations]}
  crosscheck:
    type: object
    additionalProperties: false
    properties:
      reference: {type: string}
      margins:
        type: object
        description: >-
          per measure of the runs table, the equivalence margin as a fraction of the reference's
          mean, stated before the runs with why (studies/crosscheck.py)
        minProperties: 1
        propertyNames: {enum: [e_diss_3periods, decay_time, crossing_time, fit_decay_time, knee_time, e_diss_total]}
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            relative: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
            why: {type: string, minLength: 1}
          required: [relative, why]
      known_differences:
        type: object
        description: per engine, "study/case" -> the measured cause of a difference (shown where the case disagrees)
        additionalProperties:
          type: object
          propertyNames: {pattern: "^[A-Za-z0-9_.-]+/[A-Za-z0-9_.-]+$"}
          additionalProperties: {type: string, minLength: 1}
    required: [reference, margins]
  verification:
    type: object
    additionalProperties: false
    properties:
      enabled: {type: boolean}
      scene: {type: string}
      restitution:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        minItems: 1
      tolerance: {type: number, exclusiveMinimum: 0}
      oblique:
        type: object
        additionalProperties: false
        description: oblique impacts on the floor and on a sphere, in the verification scene's box (studies/oblique.py)
        properties:
          angles:
            type: array
            items: {type: number, minimum: 0, exclusiveMaximum: 90}
            minItems: 1
            uniqueItems: true
          targets:
            type: array
            items: {enum: [wall, sphere]}
            minItems: 1
            uniqueItems: true
            description: what the sphere hits, the floor or a free identical sphere at rest
          speed: {type: number, exclusiveMinimum: 0, description: "impact speed on the wall, m/s"}
          pair_speed: {type: number, exclusiveMinimum: 0, description: "impact speed on the sphere, m/s"}
          friction: {type: number, exclusiveMinimum: 0}
          restitution: {type: number, exclusiveMinimum: 0, maximum: 1}
          gross_tolerance: {type: number, exclusiveMinimum: 0}
          partial_tolerance: {type: number, exclusiveMinimum: 0}
        required: [angles, targets, speed, friction, restitution, gross_tolerance, partial_tolerance]
        if: {properties: {targets: {contains: {const: sphere}}}}
        then: {required: [pair_speed]}
    required: [enabled]
    if: {properties: {enabled: {const: true}}}
    then: {required: [enabled, scene, restitution, tolerance]}
  accuracy:
    type: object
    additionalProperties: false
    description: the accuracy-versus-cost study (its own target `accuracy`), run on its own engines and seeds
    properties:
      enabled: {type: boolean, description: part of `rule all` and the report}
      study: {type: string, description: the study file (config/studies/accuracy.yaml)}
      converged:
        type: string
        pattern: "^[A-Za-z0-9_]+/[A-Za-z0-9_]+$"
        description: study/case of the finest setting, every error is measured against it
      paper_case:
        type: [string, "null"]
        pattern: "^[A-Za-z0-9_]+/[A-Za-z0-9_]+$"
        description: study/case of the paper's own setting (ringed on the plot)
      default_case:
        type: [string, "null"]
        pattern: "^[A-Za-z0-9_]+/[A-Za-z0-9_]+$"
        description: study/case of the pipeline's default setting (is it on the Pareto front? results/accuracy/settings.csv, on_front)
      engines:
        type: array
        items: {type: string, enum: [reference, liggghts, yade]}
        minItems: 1
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 2
      engine_seeds:
        type: object
        additionalProperties: {type: integer, minimum: 2}
      engine_cases:
        type: object
        description: per engine, the only study/case settings it runs (default every one)
        additionalProperties:
          type: array
          minItems: 2
          items: {type: string, pattern: "^[A-Za-z0-9_]+/[A-Za-z0-9_]+$"}
      targets:
        type: array
        description: accuracies (relative error) to recommend the cheapest setting for
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        minItems: 1
      measures:
        type: array
        description: the metrics whose errors are judged (studies/accuracy_pooled.py MEASURES)
        items: {type: string, enum: [e_diss_3periods, decay_time, fit_decay_time, active_rate, tail_rate]}
        minItems: 1
      deterministic:
        type: object
        additionalProperties: false
        description: every setting from one released bed per seed, against the engine's finest step
        properties:
          seeds:
            type: array
            items: {type: integer, minimum: 0}
            minItems: 1
          engine_seeds:
            type: object
            additionalProperties: {type: integer, minimum: 1}
          duration: {type: number, exclusiveMinimum: 0, description: s after release}
          output_interval: {type: number, exclusiveMinimum: 0, description: s between rows}
          parting: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: box difference / release amplitude at which runs have parted}
          times:
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 1
          finer:
            type: object
            description: per engine, stiff step fractions below the converged one run only here
            additionalProperties:
              type: array
              minItems: 1
              items: {type: number, exclusiveMinimum: 0, maximum: 1}
          variants:
            type: object
            description: per engine, named engine-option sets run at the default setting (the first is their yardstick)
            additionalProperties:
              type: object
              minProperties: 2
              propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
              additionalProperties: {type: object}
        required: [seeds, duration, output_interval, parting, times, finer]
    required: [enabled]
    if: {properties: {enabled: {const: true}}}
    then: {required: [enabled, study, converged, engines, seeds, targets]}
  stability:
    type: object
    additionalProperties: false
    description: the hard cases (target `stability`, not part of `rule all`)
    properties:
      study: {type: string, description: the case file (config/studies/stability.yaml)}
      engines:
        type: array
        items: {type: string, enum: [reference, liggghts, yade]}
        minItems: 1
    required: [study, engines]
  hypotheses:
    type: object
    additionalProperties: false
    description: the hypothesis study (target `hypotheses`, not part of `rule all`)
    properties:
      study: {type: string, description: the set file (config/studies/hypotheses.yaml)}
      sets:
        type: array
        items: {type: string}
        minItems: 1
        description: run only these sets (and the sets they read runs or calibrations from); default every set
      seeds:
        type: array
        items: {type: integer, minimum: 0}
        minItems: 2
        uniqueItems: true
        description: packing seeds instead of the study file's (a replicate on a second, disjoint sample)
      replicate_of:
        type: string
        description: >-
          the verdicts table (verdicts.csv) of a first sample on other seeds; results/hypotheses/replication.csv
          then says which verdicts replicate
    required: [study]
  forced:
    type: object
    additionalProperties: false
    description: the forced-response study (target `forced`, not part of `rule all`; docs/results/forced/)
    properties:
      study: {type: string, description: the forced study file (config/studies/forced.yaml)}
    required: [study]
  joint_calibration:
    type: object
    additionalProperties: false
    description: a calibration of several unknowns (target `joint_calibration`, not part of `rule all`; docs/results/calibration/)
    properties:
      file: {type: string, description: the calibration file (config/calibration/*.yaml)}
    required: [file]
required: [studies, engines, seeds, calibration, crosscheck, verification]
