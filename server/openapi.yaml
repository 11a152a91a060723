openapi: 3.0.3
info:
  title: Tessera render service
  version: 0.1.0
  description: |
    `tessera serve`: a glTF scene and a render config in, a linear-RGB OpenEXR
    image with timing and hit-count stats out.

    Jobs run one at a time on one dispatcher thread, each in the process's
    long-lived oneTBB arena for its thread count, so a job's `threads` is the
    parallelism it gets. HTTP worker threads parse, validate, queue, wait and
    encode; they never render.

    Every error answers `{"error": {"code", "message", "field"}}`; bad input
    is always a 4xx, never a 500.

    With `--token-file`, every /v1 path and the web page need a bearer token
    (401 `unauthorized` otherwise; the page also takes it from the cookie
    `tessera_token`, set by `GET /?token=TOKEN`); /healthz and /metrics stay
    open. Any request may get 408 `timeout` (headers later than
    --header-timeout, a body slower than --min-body-rate), 431
    `headers_too_large` (past --max-header-bytes or --max-header-lines) or,
    at connect, 503 `too_many_connections` (past --max-connections or
    --max-client-connections).
servers:
  - url: http://127.0.0.1:8080
  - url: https://127.0.0.1:8080
    description: with --tls-cert and --tls-key
paths:
  /:
    get:
      summary: The web page (HTML; its script and style under /ui/)
      responses:
        '200':
          description: The page, compiled into the server.
          content: {text/html: {schema: {type: string}}}
  /ui/{file}:
    parameters:
      - {name: file, in: path, required: true, schema: {type: string}}
    get:
      summary: The web page's script and style sheet
      responses:
        '200':
          description: The file.
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/render:
    post:
      summary: Render and wait for the image
      description: |
        Queues a job and waits for it. A client that disconnects while it
        waits cancels its job. The answer is the EXR (stats in the
        `X-Tessera-Stats` header), JSON with `Accept: application/json`, or
        an 8-bit sRGB PNG with `Accept: image/png`.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/RenderRequest'}
      responses:
        '200':
          description: The rendered image.
          headers:
            X-Tessera-Stats:
              description: |
                The stats document (the CLI's `--stats` JSON: timings, ray and
                test counts, accel choice, warnings, effective config),
                compact and ASCII. Over 7000 bytes, its lists (warnings,
                features_left_out, per-thread figures) are replaced by counts
                and `"truncated": true`; the full document is in the EXR header
                and in GET /v1/jobs/{id}.
              schema: {type: string}
            X-Tessera-Job:
              description: The job's id (GET /v1/jobs/{id} shows it afterwards).
              schema: {type: string}
          content:
            image/x-exr:
              schema: {type: string, format: binary}
            image/png:
              schema: {type: string, format: binary}
            application/json:
              schema:
                type: object
                properties:
                  id: {type: string}
                  stats: {$ref: '#/components/schemas/Stats'}
                  image_exr_base64: {type: string, format: byte}
        '400': {$ref: '#/components/responses/Malformed'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: The job was cancelled (DELETE /v1/jobs/{id}) before it finished.
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
        '411': {$ref: '#/components/responses/LengthRequired'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/FormBody'}
        '422': {$ref: '#/components/responses/Invalid'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/jobs:
    get:
      summary: The jobs the server knows, newest first, with cursor paging
      parameters:
        - {name: state, in: query, schema: {type: string, enum: [queued, running, done, failed, cancelled]}}
        - {name: batch, in: query, schema: {type: string}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 100}}
        - {name: after, in: query, description: The `next` of the page before., schema: {type: string, pattern: '^[0-9]+$'}}
      responses:
        '200':
          description: One page.
          content:
            application/json:
              schema:
                type: object
                properties:
                  jobs: {type: array, items: {$ref: '#/components/schemas/JobStatus'}}
                  next: {type: string, nullable: true, description: The cursor of the next page; null on the last.}
        '422': {$ref: '#/components/responses/Invalid'}
    post:
      summary: Queue a render and return at once
      description: |
        With a data directory the 202 is sent only once the job is committed
        to the job store (SQLite, synchronous=FULL): it survives a crash of
        the server. The request is checked when it arrives (config, limits,
        the scene parsed and converted with images read by their headers,
        its estimated memory against half of --max-memory) and loaded, its
        textures decoded, only when the job runs: a queued job holds the
        request's bytes.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/RenderRequest'}
      responses:
        '202':
          description: Queued.
          headers:
            Location: {schema: {type: string}, description: The job's status URL.}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobLinks'}
        '400': {$ref: '#/components/responses/Malformed'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '411': {$ref: '#/components/responses/LengthRequired'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/FormBody'}
        '422': {$ref: '#/components/responses/Invalid'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/jobs/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string, pattern: '^[0-9a-z]{1,40}$'}}
    get:
      summary: A job's state, progress, stats and error
      responses:
        '200':
          description: The job.
          content: {application/json: {schema: {$ref: '#/components/schemas/JobStatus'}}}
        '404': {$ref: '#/components/responses/NotFound'}
    patch:
      summary: Change a queued job's priority
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [priority]
              additionalProperties: false
              properties:
                priority: {type: integer, minimum: -100, maximum: 100}
      responses:
        '200':
          description: The job, in its new place in the queue.
          content: {application/json: {schema: {$ref: '#/components/schemas/JobStatus'}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: The job is no longer queued (`code` "not_queued").
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
        '422': {$ref: '#/components/responses/Invalid'}
    delete:
      summary: Cancel a job
      description: |
        A queued job is cancelled at once; a running one stops within one tile
        (the tile loop checks between tiles). The answer is the status right
        after the request.
      responses:
        '202':
          description: Cancelled or cancelling.
          content: {application/json: {schema: {$ref: '#/components/schemas/JobStatus'}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: The job had already finished (`code` "finished").
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  /v1/jobs/{id}/events:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      summary: Live progress as Server-Sent Events
      description: |
        Events `state`, `progress` (at most ten a second) and `pass`, each
        with the JobStatus as `data`. The first is always `state`; the stream
        ends after the job's final state. A quiet second sends a comment
        line (`: keep-alive`).
      responses:
        '200':
          description: The event stream.
          content: {text/event-stream: {schema: {type: string}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/image.exr:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      summary: The job's EXR
      responses:
        '200':
          description: Linear RGB and alpha (A), then the AOV channels config.aovs asks for, float (or half with config.half_float), zip; the stats document in the header attributes `tessera:*`.
          headers:
            X-Tessera-Stats: {schema: {type: string}}
          content: {image/x-exr: {schema: {type: string, format: binary}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: Not done yet (`not_ready`) or finished without an image (`no_image`).
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  /v1/jobs/{id}/image.png:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      summary: The job's image as an 8-bit sRGB PNG (the same bytes as preview.png)
      responses:
        '200':
          description: The image, clamped to [0, 1], sRGB transfer function.
          content: {image/png: {schema: {type: string, format: binary}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: Not done yet, or no image.
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  /v1/jobs/{id}/preview.png:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      summary: A tone-mapped sRGB PNG of the job's image, for people and browsers
      description: |
        Linear values clamped to [0, 1], the sRGB transfer function, 8 bits.
        While the job runs: of the tiles and passes rendered so far
        (Cache-Control no-store); 409 while it is queued.
      responses:
        '200':
          description: The preview.
          content: {image/png: {schema: {type: string, format: binary}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '409':
          description: Not done yet, or no image.
          content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
  /v1/batches:
    post:
      summary: Queue many jobs at once (a list, or a sweep over config keys)
      description: |
        Either `{"jobs": [RenderRequest, ...]}`, or `{"scene", "config",
        "sweep": {KEY: [values], ...}}`: one job per combination of the swept
        config keys, keys in the order written, the last varying fastest. The
        whole batch is validated first and queued whole, or not at all; it may
        hold at most --max-queue jobs.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - type: object
                  required: [jobs]
                  additionalProperties: false
                  properties:
                    jobs:
                      type: array
                      minItems: 1
                      items: {$ref: '#/components/schemas/RenderRequest'}
                - type: object
                  required: [scene, sweep]
                  additionalProperties: false
                  properties:
                    scene: {$ref: '#/components/schemas/Scene'}
                    config: {$ref: '#/components/schemas/Config'}
                    sweep:
                      type: object
                      description: Config keys (not scene_index) to non-empty lists of values.
                      additionalProperties: {type: array, minItems: 1}
                      example: {threads: [1, 2, 4], sampler: [halton-owen, independent]}
      responses:
        '202':
          description: Queued.
          content:
            application/json:
              schema:
                type: object
                properties:
                  id: {type: string}
                  status_url: {type: string}
                  jobs: {type: array, items: {$ref: '#/components/schemas/JobLinks'}}
        '400': {$ref: '#/components/responses/Malformed'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '411': {$ref: '#/components/responses/LengthRequired'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/FormBody'}
        '422': {$ref: '#/components/responses/Invalid'}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/batches/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    delete:
      summary: Cancel the batch's unfinished jobs
      responses:
        '202':
          description: The batch report right after the request.
          content: {application/json: {schema: {type: object}}}
        '404': {$ref: '#/components/responses/NotFound'}
    get:
      summary: Every job of a batch and a summary that compares like with like
      description: |
        Speed-up and efficiency compare only jobs of the same scene whose
        configs differ in `threads` alone (a group); each is measured against
        the group's job with the fewest threads (its baseline; a failed or
        cancelled job is passed over). A sweep renders one scene; in a listed
        batch a named scene is the same scene as another entry of that name,
        and every inline scene is its own. Jobs in no group, or whose
        baseline is not done yet, have null speed-up and efficiency ("–" in
        the table).
      responses:
        '200':
          description: The batch.
          content:
            application/json:
              schema:
                type: object
                properties:
                  id: {type: string}
                  state: {type: string, enum: [queued, running, done, partial]}
                  jobs:
                    type: array
                    items: {$ref: '#/components/schemas/JobStatus'}
                  summary:
                    type: object
                    properties:
                      baseline: {type: string, description: How each row's baseline is chosen, in words.}
                      rows:
                        type: array
                        items:
                          type: object
                          properties:
                            index: {type: integer}
                            id: {type: string}
                            label: {type: object, description: 'The sweep values, or {"entry": i}'}
                            scene: {type: string, nullable: true, example: cornell-bunny, description: 'The scene''s label ("inline glTF" for an inline one); null once the job expired.'}
                            width: {type: integer, nullable: true}
                            height: {type: integer, nullable: true}
                            spp: {type: number, nullable: true, description: Samples per pixel rendered (the config's X·Y until done).}
                            threads: {type: integer, nullable: true}
                            state: {type: string}
                            render_seconds: {type: number, nullable: true, description: The tile loop's wall time, once done.}
                            group: {type: integer, nullable: true, description: 'Jobs with the same group differ in threads alone; null: in no group.'}
                            baseline: {type: integer, nullable: true, description: The index of the row this one is compared with.}
                            speedup: {type: number, nullable: true, description: 'Samples per second over the baseline''s: render_seconds of the baseline / this row''s at equal spp.'}
                            efficiency: {type: number, nullable: true, description: speedup / (threads / the baseline's threads).}
                            est_relmse: {type: number, nullable: true, description: The render's own relMSE estimate (null below 2 spp).}
                            relmse: {type: number, nullable: true, description: relMSE against the config's reference; null without one.}
                      table: {type: string, description: The same as aligned text.}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/scenes:
    get:
      summary: The named scenes (the .gltf and .glb files of --scenes)
      responses:
        '200':
          description: The scenes.
          content:
            application/json:
              schema:
                type: object
                properties:
                  scenes:
                    type: array
                    items:
                      type: object
                      properties:
                        name: {type: string}
                        file: {type: string}
                        bytes: {type: integer}
  /healthz:
    get:
      summary: Liveness
      responses:
        '200':
          description: Serving.
          content:
            application/json:
              schema:
                type: object
                properties:
                  status: {type: string, enum: [ok]}
                  queue_length: {type: integer}
                  ranks: {type: integer, description: "MPI ranks jobs render on (serve --mpi); 1 alone"}
        '503': {$ref: '#/components/responses/Unavailable'}
  /metrics:
    get:
      summary: Prometheus text exposition
      description: |
        tessera_http_requests_total{route,code} (route is the route pattern,
        "other" for anything else), tessera_jobs{state} (jobs accepted since
        start, by the state they are in now), tessera_queue_length,
        tessera_rays_traced_total, tessera_render_seconds_total,
        tessera_renders_total, tessera_scene_cache_{hits,misses,evictions}_total,
        tessera_scene_cache_bytes, tessera_token_requests_total{token} (by the
        token's name), tessera_unauthorized_requests_total,
        tessera_http_connections_open, tessera_http_connections_refused_total,
        tessera_environment_cache_{hits,misses}_total, tessera_mpi_ranks,
        tessera_rank_tiles_total{rank} (tiles each MPI rank rendered).
      responses:
        '200':
          description: The metrics.
          content: {text/plain: {schema: {type: string}}}
security:
  - {}
  - bearer: []
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: One of the tokens of `tessera serve --token-file`, when it is given.
  schemas:
    RenderRequest:
      type: object
      required: [scene]
      additionalProperties: false
      properties:
        scene: {$ref: '#/components/schemas/Scene'}
        config: {$ref: '#/components/schemas/Config'}
        priority: {type: integer, minimum: -100, maximum: 100, default: 0, description: Higher runs first; FIFO within a priority.}
        max_attempts: {type: integer, minimum: 1, maximum: 10, default: 2, description: Renders started before a failure that is not the input's is final.}
    Scene:
      description: Exactly one of the three.
      oneOf:
        - type: object
          required: [name]
          additionalProperties: false
          properties:
            name:
              type: string
              pattern: '^[A-Za-z0-9_-][A-Za-z0-9._-]{0,127}$'
              description: A file NAME.gltf or NAME.glb in --scenes (see GET /v1/scenes). It may read only files inside that folder.
        - type: object
          required: [gltf]
          additionalProperties: false
          properties:
            gltf:
              type: object
              description: A whole glTF 2.0 document; buffers must be data URIs (no file is ever read for an inline scene).
        - type: object
          required: [glb_base64]
          additionalProperties: false
          properties:
            glb_base64: {type: string, format: byte, description: A GLB file, base64 (RFC 4648, padded).}
    Config:
      type: object
      additionalProperties: false
      description: Every key optional; unknown keys are refused (422 naming config.KEY). Limits of the server apply (422 limit_exceeded).
      properties:
        width: {type: integer, minimum: 1, maximum: 65536, default: 500}
        height: {type: integer, minimum: 1, maximum: 65536, default: 500}
        spp:
          description: Jittered strata per pixel, [X, Y] or one number X (= [X, 1]); width x height x X x Y is held to --max-samples.
          oneOf:
            - {type: integer, minimum: 1}
            - {type: array, items: {type: integer, minimum: 1}, minItems: 2, maxItems: 2}
          default: [3, 3]
        light_samples:
          oneOf:
            - {type: integer, minimum: 1, maximum: 64}
            - {type: array, items: {type: integer, minimum: 1, maximum: 64}, minItems: 2, maxItems: 2}
          default: [1, 1]
        max_depth: {type: integer, minimum: 0, description: 'Scattering events; held to --max-depth', default: 10}
        nee_at_max_depth: {type: boolean, default: true}
        tlas: {type: string, enum: ['off', 'on', auto], default: auto}
        accel: {type: string, enum: [bvh2, bvh4, bvh8], default: bvh8}
        threads: {type: integer, minimum: 0, description: '0 = all hardware threads; more than --max-threads is refused (422)', default: 1}
        sampler: {type: string, enum: [halton-owen, halton-permute, halton-none, sobol-owen, independent], default: halton-owen}
        seed: {type: integer, minimum: 0, default: 0}
        tile_size: {type: integer, minimum: 1, maximum: 4096, default: 32}
        tile_order: {type: string, enum: [row-major, morton, spiral], default: row-major}
        rr_depth: {type: integer, minimum: 0, default: 0}
        clamp: {type: number, minimum: 0, default: 0}
        scene_index: {type: integer, minimum: -1, default: -1}
        half_float: {type: boolean, default: false}
        time_limit_s: {type: number, minimum: 0, default: 0}
        target_relmse: {type: number, minimum: 0, default: 0}
        max_spp: {type: integer, minimum: 0, default: 0}
        adaptive:
          description: 'Adaptive sampling: null or false (off), or {"threshold": t > 0, "min_spp": 16, "max_spp": 1024}'
          oneOf:
            - {type: 'null'}
            - {type: boolean, enum: [false]}
            - type: object
              required: [threshold]
              additionalProperties: false
              properties:
                threshold: {type: number, exclusiveMinimum: 0}
                min_spp: {type: integer, minimum: 2, maximum: 16777216, default: 16}
                max_spp: {type: integer, minimum: 2, maximum: 16777216, default: 1024}
        reference: {type: string, description: 'A file in the named scene''s folder', default: ''}
        variant: {type: string, description: '"auto", "full" or a compiled variant''s name', default: auto}
        render_path: {type: string, description: 'Old name of variant, accepted for one release'}
        camera:
          description: '"auto" (the file''s first camera, else a view framing the scene), a camera index, {"position", "look_at", "up", "yfov_deg"} or {"fit": true, "azimuth_deg", "elevation_deg", "yfov_deg"}'
          oneOf:
            - {type: string, enum: [auto]}
            - {type: integer, minimum: 0}
            - {type: object}
          default: auto
        environment:
          description: '"auto" (radiance 1 when the scene has no light), "none", [r, g, b], {"radiance": [r, g, b], "visible": true} or {"image": FILE or data: URI, "strength": 1, "rotation_deg": 0, "visible": true}; a FILE lies in the named scene''s folder'
          oneOf:
            - {type: string, enum: [auto, none]}
            - {type: array, items: {type: number, minimum: 0}, minItems: 3, maxItems: 3}
            - {type: object}
          default: auto
        aovs:
          type: array
          items: {type: string, enum: [albedo, normal, depth, position]}
          uniqueItems: true
          default: []
    JobLinks:
      type: object
      properties:
        id: {type: string}
        status_url: {type: string}
        image_url: {type: string}
        image_png_url: {type: string}
        preview_url: {type: string}
        events_url: {type: string}
    JobStatus:
      type: object
      properties:
        id: {type: string}
        state: {type: string, enum: [queued, running, done, failed, cancelled]}
        progress: {type: number, minimum: 0, maximum: 1, description: 'The fraction of the planned work: tiles of one pass, or of a progressive job''s budget (time, max_spp, samples predicted for target_relmse).'}
        scene: {type: string}
        width: {type: integer}
        height: {type: integer}
        spp: {type: integer, description: Samples per pixel of one round (X x Y).}
        priority: {type: integer}
        attempts: {type: integer}
        max_attempts: {type: integer}
        durable: {type: boolean, description: In the job store (survives a restart); false for POST /v1/render and --ephemeral.}
        created_at: {type: number, description: Unix seconds.}
        started_at: {type: number, nullable: true}
        finished_at: {type: number, nullable: true}
        passes: {type: integer, description: Passes finished by the current attempt.}
        batch: {type: string, nullable: true}
        queued_seconds: {type: number}
        running_seconds: {type: number}
        stats:
          allOf: [{$ref: '#/components/schemas/Stats'}]
          nullable: true
        error:
          allOf: [{$ref: '#/components/schemas/ErrorBody'}]
          nullable: true
    Stats:
      type: object
      description: The CLI's stats document (tessera render --stats); see README.
      properties:
        load_seconds: {type: number}
        build_seconds: {type: number}
        render_seconds: {type: number}
        rays:
          type: object
          properties:
            camera: {type: integer}
            bounce: {type: integer}
            shadow: {type: integer}
            total: {type: integer}
        mrays_per_second: {type: number}
        triangle_tests: {type: integer}
        box_tests: {type: integer}
        hits: {type: integer}
        threads: {type: integer}
        cancelled: {type: boolean}
        warnings: {type: array, items: {type: string}}
        config: {$ref: '#/components/schemas/Config'}
      additionalProperties: true
    ErrorBody:
      type: object
      required: [code, message, field]
      properties:
        code:
          type: string
          description: |
            malformed_json, too_deep, malformed (400); forbidden (403);
            not_found (404); finished, not_ready, no_image, cancelled (409);
            length_required (411); payload_too_large (413);
            unsupported_media_type (415); invalid,
            limit_exceeded, over_budget (422); queue_full, shutting_down (503);
            render_failed, internal (500: a bug, never bad input).
        message: {type: string}
        field: {type: string, nullable: true, description: 'Where in the request: config.width, scene.gltf: accessors[3], sweep.threads[2] ...'}
    Error:
      type: object
      properties:
        error: {$ref: '#/components/schemas/ErrorBody'}
  responses:
    Malformed:
      description: Malformed JSON (or nested deeper than 64 levels), bad base64, or a glTF/GLB that does not parse.
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Forbidden:
      description: The scene refers to a file it may not read (any file for inline scenes; outside its folder for named ones).
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    NotFound:
      description: No such scene, job or batch.
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    LengthRequired:
      description: A Transfer-Encoding other than chunked; send a Content-Length or a chunked body. The connection is closed.
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    FormBody:
      description: A form body (application/x-www-form-urlencoded or multipart/form-data); send Content-Type application/json. The connection is closed.
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    TooLarge:
      description: The body exceeds --max-body-bytes.
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Invalid:
      description: Valid JSON with invalid values (types, ranges, unknown keys, glTF indices and accessors), or over a limit of the server (code limit_exceeded, the message names the serve flag), or a request whose estimated memory (its scene as loaded, textures by their headers, and its film) exceeds half of --max-memory (code over_budget, naming the accessor, image or config.width and the limit; checked before anything is allocated).
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
    Unavailable:
      description: The queue is full (queue_full, with Retry-After) or the server is shutting down.
      content: {application/json: {schema: {$ref: '#/components/schemas/Error'}}}
