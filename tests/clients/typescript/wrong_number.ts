// Must NOT type-check: duration_s is a number, not a string.
import type { paths } from "./api";

type JobRequest = paths["/v1/jobs"]["post"]["requestBody"]["content"]["application/json"];

export const wrong: JobRequest = { type: "moored", duration_s: "600" }; // expect-error
