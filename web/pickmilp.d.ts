// TypeScript declarations of PickMILP's JS API, `window.pickmilp` (see docs/js-api.md).
// Shipped with the web build next to index.html.

/** A scene, `pickmilp-scene/1` (see ARCHITECTURE.md, "Formats"; its JSON Schema,
 * `pickmilp-scene-1.schema.json`, ships beside this file and a test keeps the two in step). */
export interface PickmilpScene {
  format: 'pickmilp-scene/1';
  name: string;
  description?: string;
  workspace: { min: [number, number, number]; max: [number, number, number] };
  end_effectors: { name: string; size: [number, number, number]; start: [number, number, number]; max_speed: [number, number, number] }[];
  deliveries: { name: string; size: [number, number, number]; start: [number, number, number]; target: [number, number, number]; margin?: [number, number, number] }[];
  obstacles?: { name: string; center: [number, number, number]; size: [number, number, number] }[];
  buffers?: { name: string; center: [number, number, number]; size: [number, number, number] }[];
  planning: { dt: number; steps: number; alpha?: number; max_grasps?: number };
}

/** How a solve ended. */
export type PickmilpStatus = 'optimal' | 'feasible' | 'infeasible' | 'time_limit' | 'node_limit' | 'cancelled' | 'error';

/** One step of a plan: each gripper's centre and action, each delivery's centre. */
export interface PickmilpStep {
  t: number;
  end_effectors: { position: [number, number, number]; action: 'move' | 'pick' | 'carry' | 'place' | 'set_down'; delivery: string | null }[];
  deliveries: [number, number, number][];
}

/** A plan, `pickmilp-plan/1` (its JSON Schema: `pickmilp-plan-1.schema.json`). Only plans with
 * `verified: true` have steps. */
export interface PickmilpPlan {
  format: 'pickmilp-plan/1';
  status: PickmilpStatus;
  model: 'baseline' | 'hard' | 'hard-soft';
  printed_hard: boolean;
  solver: 'highs' | 'microlp' | 'highs-wasm' | 'cbc';
  dt: number;
  objective: number | null;
  j_time: number | null;
  j_dist: number | null;
  j_route: number | null;
  completion_step: number | null;
  stats: {
    binaries: number; continuous: number; constraints: number; seconds: number;
    first_plan_seconds: number | null; nodes: number | null; lp_iterations: number | null; mip_gap: number | null;
    [more: string]: number | null | undefined;
  };
  verified: boolean;
  /** Why the verifier refused the solver's plan (left out when empty). */
  violations?: string[];
  /** Why there is no plan (left out when empty). */
  reasons?: { message: string; objects: unknown[]; [more: string]: unknown }[];
  /** The backend's message, if any. */
  message?: string;
  steps: PickmilpStep[];
}

/** The options of `solve()`; any other key is an error. Defaults in brackets. */
export interface PickmilpSolveOptions {
  /** ['hard'] */
  model?: 'baseline' | 'hard' | 'hard-soft';
  /** ['highs-wasm'] */
  solver?: 'highs-wasm' | 'microlp';
  /** [30] seconds, in (0, 3600] */
  timeLimitSecs?: number;
  /** [false] the Hard models' Eqs. (31)–(33) as printed (solved without the fast mode) */
  printedHard?: boolean;
  /** [true] the fast exact mode */
  fast?: boolean;
}

/** The LP relaxation of a scene's model (`relax()`): fractional, never a plan. */
export interface PickmilpRelaxation {
  model: 'baseline' | 'hard' | 'hard-soft';
  printedHard: boolean;
  /** The relaxation's optimum: the model's root LP bound. */
  objective: number;
  /** endEffectors[i][t]: gripper i's centre at step t (m). */
  endEffectors: [number, number, number][][];
  /** deliveries[j][t]: delivery j's centre at step t (m). */
  deliveries: [number, number, number][][];
  /** grasp[i][j][t] in [0, 1]. */
  grasp: number[][][];
  /** Each collision pair's region values z[r][t] in [0, 1]. */
  pairs: { kind: string; a: number; b: number; z: number[][] }[];
}

/** A progress report of a running solve (null where the backend cannot say). */
export interface PickmilpProgress {
  seconds: number;
  primalBound: number | null;
  dualBound: number | null;
  nodes: number | null;
}

/** One model's row of `compare()`: the outcome's numbers, or why the solve did not run. */
export interface PickmilpCompareRow {
  model: 'baseline' | 'hard' | 'hard-soft';
  printedHard: boolean;
  label: string;
  status?: string;
  verified?: boolean;
  /** Binaries of the model as solved (built over t = 0..stepsBuilt). */
  binaries?: number;
  rows?: number;
  /** Binaries of the model over the scene's whole horizon, as the paper counts them (null past the size the comparison counts). */
  wholeBinaries?: number | null;
  /** The steps the solved model was built over: fewer than the scene's where the fast mode cut the horizon. */
  stepsBuilt?: number | null;
  /** The optimum of the model's LP relaxation as built over the whole horizon (no cut, no presolve). */
  rootLpBound?: number | null;
  /** (optimum − rootLpBound) / optimum for a proven optimum: the formulation's root gap. */
  rootGap?: number | null;
  binariesPresolved?: number | null;
  nodes?: number | null;
  lpIterations?: number | null;
  seconds?: number;
  jTime?: number | null;
  jDist?: number | null;
  jRoute?: number | null;
  objective?: number | null;
  error?: string;
}

/** One thing the verifier found wrong with a refused plan. */
export interface PickmilpViolation {
  /** The step (the first of the segment, for a collision), or null. */
  t: number | null;
  message: string;
  /** The boxes it is about, by name (both boxes of a collision). */
  objects: string[];
}

/** The rejected plan of the scene on screen: its reasons, never its trajectory. */
export interface PickmilpRejection {
  /** Whether the rejected-plan mode shows it. */
  inspecting: boolean;
  violations: PickmilpViolation[];
}

/**
 * `window.pickmilp`. Listeners may call any of these functions. After an internal error of the
 * app every function throws (`solve()` and `compare()` reject) an Error whose message begins
 * "the app stopped after an internal error:".
 */
export interface PickmilpApi {
  /** The app's version. */
  readonly version: string;
  /** Validates the scene, JSON text or an object (throws an Error naming the field), and makes it the app's scene at its next frame. */
  loadScene(scene: string | object): void;
  /** The app's scene as JSON. */
  scene(): string;
  /** The app's scene as an object. */
  sceneObject(): object;
  /** Solves the app's scene; resolves with the outcome as plan JSON (any status); rejects on bad options, a running solve, an invalid scene, a backend that could not run, or a cancel before any plan. */
  solve(options?: PickmilpSolveOptions): Promise<string>;
  /** Stops the running solve: its promise resolves with the best verified plan it reported (its own status, 'feasible' for the fast mode's first plan; its message says it was stopped), or rejects when it had none. */
  cancel(): void;
  /** The verified plan of the scene on screen as JSON, or null (none yet, or the scene was edited since). */
  plan(): string | null;
  /** `plan()` as an object, or null. */
  planObject(): PickmilpPlan | null;
  /** Adds a listener: 'progress' gets each report of a running solve, 'plan' each new verified plan of the scene on screen (as an object). Throws on an unknown event. */
  on(event: 'progress', listener: (report: PickmilpProgress) => void): void;
  on(event: 'plan', listener: (plan: PickmilpPlan) => void): void;
  /** Removes a listener added with `on` (it is not called again, not even later in the event being told). */
  off(event: 'progress' | 'plan', listener: (value: never) => void): void;
  /** Solves the scene with every model in turn (and the Hard models as printed with `printedHard: true`); resolves with one row per model. */
  compare(options?: Omit<PickmilpSolveOptions, 'model'>): Promise<PickmilpCompareRow[]>;
  /** The rejected plan of the scene on screen (the last solve returned a plan the verifier refused), or null. */
  rejection(): PickmilpRejection | null;
  /** Starts (true, the default) or ends the rejected-plan mode at the next frame; whether there is a rejected plan to inspect. */
  inspectRejected(on?: boolean): boolean;
  /** Frames the app has painted. */
  frameCount(): number;
  /** Solves the LP relaxation of the scene's model (`options.model`, with `options.solver`) and draws it in the view in place of the plan; never a plan. */
  relax(options?: PickmilpSolveOptions): Promise<PickmilpRelaxation>;
  /** The app's status line and what it shows of the scene on screen (a plan, an earlier version's plan marked stale, the LP relaxation, a rejected plan). */
  status(): { text: string | null; isError: boolean; planShown: boolean; stalePlanShown: boolean; relaxationShown: boolean; rejectedShown: boolean };
  /** The Plan panel's settings (what the user or a share link set), in `solve()`'s option names. */
  settings(): Required<PickmilpSolveOptions>;
}

declare global {
  interface Window {
    pickmilp: PickmilpApi;
  }
}
