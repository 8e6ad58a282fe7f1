// Must NOT type-check: a moored job has no `tow` (the server answers 422 for it too).
import type { paths } from "./api";

type JobRequest = paths["/v1/jobs"]["post"]["requestBody"]["content"]["application/json"];

export const wrong: JobRequest = { type: "moored", tow: { line_length_m: 300 } }; // expect-error
