/*
 * play.c: play a sinew creature and program live, as a game loop would,
 * with libsinew.
 *
 *   cc examples/c/play.c -I crates/sinew-ffi/include target/release/libsinew.a -lm -lpthread -ldl -o play
 *   ./play examples/creatures/inchworm.toml examples/programs/inchworm.json 5
 *
 * or, with libsinew installed (scripts/install-libsinew PREFIX):
 *
 *   cc examples/c/play.c $(pkg-config --cflags --libs --static sinew) -o play
 *
 * Frames of irregular length (a jittery frame rate between about 20 and 200
 * frames per second) drive sinew_player_tick; after every frame the
 * particle positions are printed as CSV: step,particle,x,y. The motion is
 * the same bits at any frame rate: row for row, the positions equal those
 * `sinew trace` writes at the same steps.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

#include "sinew.h"

static int check(SinewStatus status, const char *what) {
    if (status != SINEW_STATUS_OK) {
        fprintf(stderr, "%s failed (status %d): %s\n", what, (int)status, sinew_last_error());
        return 1;
    }
    return 0;
}

/* A tiny deterministic generator for the frame jitter (the jitter need not
 * be reproducible for the motion to be: any frames adding up to the same
 * time give the same steps; it is seeded only so the test can repeat it). */
static uint64_t next_random(uint64_t *state) {
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return *state >> 33;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s CREATURE.toml PROGRAM.json SECONDS [SEED]\n", argv[0]);
        return 2;
    }
    double seconds = atof(argv[3]);
    uint64_t seed = argc > 4 ? strtoull(argv[4], NULL, 10) : 1;
    if (sinew_version() != SINEW_VERSION) {
        fprintf(stderr, "sinew.h is for libsinew %d but the library is %u\n", SINEW_VERSION, sinew_version());
        return 1;
    }
    fprintf(stderr, "libsinew %u\n", sinew_version());

    SinewCreature *creature = NULL;
    SinewProgram *program = NULL;
    SinewPlayer *player = NULL;
    if (check(sinew_creature_from_file(argv[1], &creature), "loading the creature")) return 2;
    if (check(sinew_program_from_file(argv[2], &program), "loading the program")) return 2;
    if (check(sinew_player_new(creature, program, &player), "making the player")) return 1;

    /* Ask how large the positions buffer must be: a null buffer of capacity 0. */
    size_t needed = 0;
    if (check(sinew_player_positions(player, NULL, 0, &needed), "sizing the buffer")) return 1;
    size_t particles = needed / 2;
    double *xy = malloc(sizeof(double) * needed);
    if (xy == NULL) return 1;
    fprintf(stderr, "%s: %zu particles, first `%s`, %u op-codes at %u Hz, physics at %u Hz\n",
            argv[1], particles, sinew_creature_particle_name(creature, 0),
            sinew_creature_opcode_count(creature), sinew_creature_opcode_hz(creature),
            sinew_creature_physics_hz(creature));

    printf("step,particle,x,y\n");
    double elapsed = 0.0;
    while (elapsed < seconds) {
        /* A frame of 5 to 50 ms. */
        double frame = 0.005 + (double)(next_random(&seed) % 45000) / 1.0e6;
        elapsed += frame;
        uint64_t ran = 0;
        if (check(sinew_player_tick(player, frame, &ran), "ticking")) return 1;
        if (check(sinew_player_positions(player, xy, needed, NULL), "reading positions")) return 1;
        uint64_t step = sinew_player_steps(player);
        for (size_t i = 0; i < particles; i++) {
            printf("%" PRIu64 ",%zu,%.17g,%.17g\n", step, i, xy[2 * i], xy[2 * i + 1]);
        }
    }

    sinew_player_free(player);
    sinew_program_free(program);
    sinew_creature_free(creature);
    free(xy);
    return 0;
}
