// Must NOT type-check: `wavy` is not a value of contact.damping.
import type { paths } from "./api";

type JobRequest = paths["/v1/jobs"]["post"]["requestBody"]["content"]["application/json"];

export const wrong: JobRequest = { type: "moored", contact: { damping: "wavy" } }; // expect-error
