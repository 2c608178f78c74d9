/* SPDX-License-Identifier: MIT
 * seismic data loaders on malformed tables: every error is refused with a message naming the
 * file, the line and the column (1-based, comment lines counted), and a good table with quoted
 * fields, "" escapes, comments, CRLF line ends and blank lines loads. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "seismic.h"
#include "test.h"

static char dir[64];

static const char *write_tmp(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f)
        return path;
    fputs(text, f);
    fclose(f);
    return path;
}

#define BODY_HEADER                                                                            \
    "key,name,a_cm,b_cm,c_cm,radius_cm,radius_rule,mass_g,density_g_cm3,status,source\n"
#define SET_HEADER                                                                             \
    "set,target,v_imp_km_s,Q0_erg_g,alpha,B_erg_cm3_g2,beta,status,stands_in_for,source,note\n"

/* Load `text` as a bodies table and check the message contains every string of `want`. */
static void bad_bodies(const char *text, const char *const *want, size_t n_want)
{
    struct seismic_bodies t = {0};
    struct dem_error err = {0};
    const char *path = write_tmp("bodies.csv", text);
    enum seismic_status st = seismic_bodies_load(&t, path, &err);
    CHECK(st != SEISMIC_OK);
    CHECK(t.n_bodies == 0);
    printf("refused: %s\n", err.message);
    CHECK(strstr(err.message, path) != NULL);
    for (size_t i = 0; i < n_want; i++) {
        if (!strstr(err.message, want[i]))
            fprintf(stderr, "  message lacks '%s'\n", want[i]);
        CHECK(strstr(err.message, want[i]) != NULL);
    }
    seismic_bodies_free(&t);
}

static void bad_sets(const char *text, const char *const *want, size_t n_want)
{
    struct seismic_threshold_sets t = {0};
    struct dem_error err = {0};
    const char *path = write_tmp("sets.csv", text);
    CHECK(seismic_threshold_sets_load(&t, path, &err) != SEISMIC_OK);
    CHECK(t.n_sets == 0);
    printf("refused: %s\n", err.message);
    for (size_t i = 0; i < n_want; i++) {
        if (!strstr(err.message, want[i]))
            fprintf(stderr, "  message lacks '%s'\n", want[i]);
        CHECK(strstr(err.message, want[i]) != NULL);
    }
    seismic_threshold_sets_free(&t);
}

#define W(...) ((const char *const[]){__VA_ARGS__}), sizeof((const char *const[]){__VA_ARGS__}) / sizeof(const char *)

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/seismic_csv_XXXXXX");
    if (!mkdtemp(dir)) {
        fprintf(stderr, "cannot make a temporary folder\n");
        return 1;
    }
    const char *good_row = "rock,Rock,,,,1e4,given,1e13,2.0,CONFIRMED,test\n";

    /* A good table: comments, blank lines, CRLF, quotes with a comma and an escaped quote. */
    {
        struct seismic_bodies t = {0};
        struct dem_error err = {0};
        const char *path = write_tmp("good.csv", "# comment\r\n" BODY_HEADER "\r\n"
                                     "rock,\"Rock, the \"\"first\"\"\",,,,1e4,given,1e13,2.0,"
                                     "CONFIRMED,\"a, b\"\r\n"
                                     "egg,Egg,300,200,100,,mean_semiaxes,1e7,1.5,INFERRED,x\n");
        enum seismic_status st = seismic_bodies_load(&t, path, &err);
        CHECK(st == SEISMIC_OK);
        if (st)
            fprintf(stderr, "%s\n", err.message);
        CHECK(t.n_bodies == 2);
        if (t.n_bodies == 2) {
            CHECK(!strcmp(t.bodies[0].name, "Rock, the \"first\""));
            CHECK(!strcmp(t.bodies[0].source, "a, b"));
            CHECK(t.bodies[1].rule == SEISMIC_RADIUS_MEAN_SEMIAXES && t.bodies[1].c == 100);
        }
        seismic_bodies_free(&t);
    }

    /* Bodies: each malformed table and what its message must say. */
    bad_bodies(BODY_HEADER "rock,Rock,,,,1e4,given,3.5e1x,2.0,CONFIRMED,t\n",
               W(":2:", "column 8 (mass_g)", "3.5e1x"));
    bad_bodies("# c\n# c\n" BODY_HEADER "\n" "rock,Rock,,,,1e4,given,,2.0,CONFIRMED,t\n",
               W(":5:", "column 8 (mass_g)", "required"));
    bad_bodies("key,name,a_cm,b_cm,c_cm,radius_cm,radius_rule,mass_g,density_g_cm3,source\n",
               W(":1:", "lacks the column 'status'"));
    bad_bodies("key,name,a_cm,b_cm,c_cm,radius_cm,radius_rule,mass_g,density_g_cm3,status,source,"
               "colour\n",
               W(":1:", "column 12", "unknown column 'colour'"));
    bad_bodies(BODY_HEADER "rock,Rock,,,,1e4,given,1e13,2.0,CONFIRMED\n",
               W(":2:", "10 fields", "header has 11"));
    bad_bodies(BODY_HEADER "rock,\"Rock,,,,1e4,given,1e13,2.0,CONFIRMED,t\n",
               W(":2:", "column 2", "quotes"));
    bad_bodies(BODY_HEADER "rock,Rock,,,,1e4,mean,1e13,2.0,CONFIRMED,t\n",
               W(":2:", "column 7 (radius_rule)", "'mean'"));
    bad_bodies(BODY_HEADER "rock,Rock,,,,-1e4,given,1e13,2.0,CONFIRMED,t\n",
               W(":2:", "column 6 (radius_cm)", "> 0"));
    bad_bodies(BODY_HEADER "rock,Rock,,,,1e4,given,1e13,2.0,SURE,t\n",
               W(":2:", "column 10 (status)", "SURE"));
    bad_bodies(BODY_HEADER "Rock!,Rock,,,,1e4,given,1e13,2.0,CONFIRMED,t\n",
               W(":2:", "column 1 (key)"));
    bad_bodies(BODY_HEADER "rock,Rock,,,,,mean_semiaxes,1e13,2.0,CONFIRMED,t\n",
               W(":2:", "needs the three axes"));
    bad_bodies(BODY_HEADER "rock,Rock,1,2,,,mean_semiaxes,1e13,2.0,CONFIRMED,t\n",
               W(":2:", "all three axes"));
    {
        char two[512];
        snprintf(two, sizeof two, BODY_HEADER "%s%s", good_row, good_row);
        bad_bodies(two, W(":3:", "defined twice"));
    }
    bad_bodies("", W("empty file"));
    {
        struct seismic_bodies t = {0};
        struct dem_error err = {0};
        CHECK(seismic_bodies_load(&t, "/nonexistent/bodies.csv", &err) == SEISMIC_ERR_IO);
        CHECK(strstr(err.message, "/nonexistent/bodies.csv") != NULL);
        printf("refused: %s\n", err.message);
    }

    /* Threshold sets. */
    bad_sets(SET_HEADER "x,rock,3,3.5e7,,0.3,1.36,CONFIRMED,,src,\n",
             W(":2:", "column 5 (alpha)", "all four constants"));
    bad_sets(SET_HEADER "x,rock,3,,,,,CONFIRMED,,src,\n",
             W(":2:", "column 4 (Q0_erg_g)", "only when the status is UNCONFIRMED"));
    bad_sets(SET_HEADER "x,rock,3,3.5e7,-0.38,0.3,1.36,CONFIRMED,nowhere,src,\n",
             W("stands in for 'nowhere'"));
    bad_sets(SET_HEADER "x,rock,3,3.5e7,0.38,0.3,1.36,CONFIRMED,,src,\n",
             W(":2:", "alpha < 0"));
    bad_sets(SET_HEADER "x,rock,-3,3.5e7,-0.38,0.3,1.36,CONFIRMED,,src,\n",
             W(":2:", "column 3 (v_imp_km_s)"));
    bad_sets(SET_HEADER "x,rock,3,3.5e7,-0.38,0.3,1.36,CONFIRMED,,src,\n"
                        "x,rock,3,3.5e7,-0.38,0.3,1.36,CONFIRMED,,src,\n",
             W(":3:", "already has a row at 3 km/s"));
    bad_sets(SET_HEADER "x,rock,3,3.5e7,-0.38,0.3,1.36,CONFIRMED,,src,\n"
                        "x,ice,5,3.5e7,-0.38,0.3,1.36,CONFIRMED,,src,\n",
             W(":3:", "share target"));

    /* A data-only change: filling in an UNCONFIRMED set's constants makes it the default. */
    {
        struct seismic_threshold_sets t = {0};
        struct dem_error err = {0};
        const struct seismic_threshold_set *s = NULL;
        const char *path = write_tmp("sets2.csv", SET_HEADER
                                     "j,porous,3,,,,,UNCONFIRMED,,J10,\n"
                                     "b,basalt,3,3.5e7,-0.38,0.3,1.36,CONFIRMED,j,BA99,\n");
        CHECK(seismic_threshold_sets_load(&t, path, &err) == SEISMIC_OK);
        CHECK(seismic_threshold_sets_find(&t, NULL, &s, &err) == SEISMIC_OK && s &&
              !strcmp(s->name, "b"));
        seismic_threshold_sets_free(&t);
        path = write_tmp("sets3.csv", SET_HEADER
                         "j,porous,3,1e7,-0.4,0.2,1.3,CONFIRMED,,J10,\n"
                         "b,basalt,3,3.5e7,-0.38,0.3,1.36,CONFIRMED,j,BA99,\n");
        CHECK(seismic_threshold_sets_load(&t, path, &err) == SEISMIC_OK);
        CHECK(seismic_threshold_sets_find(&t, NULL, &s, &err) == SEISMIC_OK && s &&
              !strcmp(s->name, "j"));
        seismic_threshold_sets_free(&t);
    }

    /* Rise estimates. */
    {
        struct seismic_rise_cases t = {0};
        struct dem_error err = {0};
        const char *path = write_tmp("rise.csv",
                                     "body,depth_cm,rise_speed_cm_s,quoted_value,quoted_unit,"
                                     "source\nitokawa,1e4,1,2.8,hours,M14\n");
        CHECK(seismic_rise_cases_load(&t, path, &err) == SEISMIC_ERR_PARSE);
        CHECK(strstr(err.message, ":2: column 5 (quoted_unit)") != NULL);
        printf("refused: %s\n", err.message);
        path = write_tmp("rise.csv", "body,depth_cm,rise_speed_cm_s,quoted_value,quoted_unit,"
                                     "source\nitokawa,1e4,0,2.8,h,M14\n");
        CHECK(seismic_rise_cases_load(&t, path, &err) == SEISMIC_ERR_PARSE);
        CHECK(strstr(err.message, ":2: column 3 (rise_speed_cm_s)") != NULL);
        seismic_rise_cases_free(&t);
    }

    const char *names[] = {"bodies.csv", "sets.csv", "sets2.csv", "sets3.csv", "good.csv",
                           "rise.csv"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char p[256];
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        unlink(p);
    }
    rmdir(dir);
    return test_exit();
}
