// Requests as a TypeScript client writes them, typed by the types openapi-typescript
// generates from GET /v1/openapi.json (api.d.ts, made by the test): a request gives only
// what it changes, so each of these must type-check (tests/clients/test_typescript_client.py).
import type { components, paths } from "./api";

type JobRequest = paths["/v1/jobs"]["post"]["requestBody"]["content"]["application/json"];
type Job = components["schemas"]["Job"];

export const minimal: JobRequest = { type: "moored" };
export const partial: JobRequest = { type: "moored", duration_s: 600, ice: { concentration: 0.6 } };
export const towed: JobRequest = {
  type: "towed",
  water: { current_m_s: [0.1, 0] },
  tow: { speed_schedule: [[0, 0.5]] },
};
export const impact: JobRequest = { type: "impact", impact: { count: 20, orientation: "mixed" } };
export const catenary: JobRequest = {
  type: "moored",
  mooring: { mode: "fixed", catenary: { count: 8 }, kx_n_m: null },
  numerics: { time_step_s: null },
};

// The resolved scenario of a job has every field: reading one needs no undefined check.
export function concentration(job: Job): number | undefined {
  const s = job.scenario;
  return s !== undefined && s.type === "moored" ? s.ice.concentration : undefined;
}
