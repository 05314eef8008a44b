/* main.c: the emolip program: the one list of its commands; finds the
 * command, parses its options, and answers --help and --version. The
 * manual page and the shell completions are made from this list and the
 * option table (completion.c: the hidden commands "completion" and
 * "manual"). */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <stdlib.h>
#include <string.h>

typedef struct command {
    const char *name;
    int id;
    int (*run)(const cli_opts *o);
    const char *usage;   /* after "emolip NAME " */
    const char *summary; /* one line, for the program's help */
    const char *about;   /* the command's help, before its options */
} command;

static const command commands[] = {
    {"say", CLI_CMD_SAY, cli_cmd_say, "[OPTIONS] [TEXT...]",
     "speak text with Festival or eSpeak NG and animate the lips",
     "Turns text into phonemes with durations with Festival, then into lip\n"
     "animation. TEXT is one utterance; without TEXT (or with '-') every line\n"
     "of standard input is one utterance, all through one Festival process,\n"
     "and the frames of all of them form one timeline. The voice follows\n"
     "--lang (it: lp_diphone, en: kal_diphone) unless --voice names one.\n"
     "The text may mark its emotion and qualifiers, as in\n"
     "  I am sorry. <emotion name=\"joy\" intensity=\"0.8\">But look!</emotion>\n"
     "(also <tension level=\"strong\">, <articulation level=\"hyper\">;\n"
     "docs/CLI.md, MARKUP). With -o DIR/ each line is an utterance of its own,\n"
     "written to DIR/0001.fap, DIR/0002.fap ... (-j N at a time), and a summary\n"
     "ends the run. An empty text is an error.\n"
     "--engine espeak-ng speaks any language of eSpeak NG instead (--lang de,\n"
     "pt-br ...), its phonemes and durations read through the IPA table.\n"},
    {"listen", CLI_CMD_LISTEN, cli_cmd_listen,
     "[OPTIONS] FILE.wav... [--text TEXT | --text-file FILE]",
     "animate the lips from recorded speech (PocketSphinx)",
     "Finds the phonemes of recorded speech with PocketSphinx and animates\n"
     "them. With the transcript (--text, --text-file) its words' phones are\n"
     "aligned to the audio; without it, words are recognised and their\n"
     "dictionary phones aligned (--recognize phones: phones directly). WAV\n"
     "files of 8 to 48 kHz (4 to 192 are read), mono or stereo, 8- to 32-bit\n"
     "integer or float; '-' reads standard input. Several files play one\n"
     "after another. The phone set is US English ARPAbet (--lang en, the\n"
     "default). --segments saves the phonemes with their times.\n"},
    {"synth", CLI_CMD_SYNTH, cli_cmd_synth, "[OPTIONS] FILE...",
     "animate the lips from phonemes with durations",
     "Reads phonemes with durations from FILE ('-': standard input) and\n"
     "writes the lip animation. Several files play one after another. The\n"
     "input format comes from the extension: .segs or .festival (Festival\n"
     "segments), .lab (HTK or MOCHA labels), .pho (MBROLA), .TextGrid\n"
     "(Praat), .tsv (PHONE<TAB>DURATION_MS), .json; or from --in-format.\n"
     "An emotion track (TextGrid tiers, TSV columns, JSON fields, or\n"
     "--emotion-track FILE) changes the emotion and qualifiers while the\n"
     "agent speaks (docs/CLI.md, EMOTION TRACKS). With --rig (or a rig's\n"
     "--format) it writes another rig's controls instead: ARKit blend\n"
     "shapes, viseme weights, Rhubarb mouth cues, viseme events.\n"
     "With -o DIR/ (or an existing directory) every input file is animated on\n"
     "its own into DIR/NAME.fap (or the --format's extension), -j N at a time,\n"
     "and a summary ends the run; --list FILE adds the files it names.\n"},
    {"plot", CLI_CMD_PLOT, cli_cmd_plot, "[OPTIONS] FILE -o FILE.svg",
     "draw the labial parameters over time as SVG",
     "Draws the seven labial parameters and the lip opening (ULH + LLH) over\n"
     "time, in millimetres, with the phoneme segmentation, as an SVG image.\n"
     "--compare EMOTION or --compare-with SETTINGS overlays a second run,\n"
     "dashed (the paper's Figure 5: --compare joy).\n"},
    {"render", CLI_CMD_RENDER, cli_cmd_render,
     "[OPTIONS] FILE [FILE2] [-o FILE.svg] [--html FILE.html]",
     "draw the face: SVG frames, a contact sheet, an HTML player",
     "Draws a neutral 2-D face deformed by the lip, jaw and nose FAPs of an\n"
     "animation: FILE is a .fap file, the JSON output of synth or say, or\n"
     "phonemes (any synth input), which are animated with the options as\n"
     "synth would. Writes one SVG per --frame or --time, a contact sheet\n"
     "(--sheet, the default: frames with the phoneme under each), and with\n"
     "--html a self-contained player page (play, pause, scrubbing, the audio\n"
     "of --wav in sync). A second FILE, or --compare EMOTION, is shown side\n"
     "by side. The face, its FAPU and the player: docs/RENDER.md.\n"},
    {"info", CLI_CMD_INFO, cli_cmd_info, "[--db PATH] [--lang L]",
     "show what a database and a language table hold",
     "Prints the database's name, format version, provenance, emotions,\n"
     "visemes and contexts, the data directory in use, the search path\n"
     "($EMOLIP_PATH, the user's data directory, the shipped data) and every\n"
     "table, emotion matrix, rig and database found along it. With --lang,\n"
     "also the table: every symbol with the visemes it maps to in the\n"
     "database, and which of them fall back to the nearest viseme.\n"},
    {"check", CLI_CMD_CHECK, cli_cmd_check, "FILE...",
     "validate databases, language tables, emotion files and rigs",
     "Loads each FILE as the kind of data its first line names (emolip-db,\n"
     "emolip-lang, emolip-emotion, emolip-rig) and prints 'FILE: ok' or the\n"
     "errors, each with its line. Check a new language table with it, then see\n"
     "what it maps each symbol to with 'emolip info --lang FILE'.\n"
     "Exits 0 when every file is valid, 2 otherwise.\n"},
    {"build-db", CLI_CMD_BUILDDB, cli_cmd_build_db,
     "[OPTIONS] CURVES LABELS [CURVES LABELS...] [-o FILE.emodb]",
     "build a viseme database from measured lip curves",
     "Extracts the target points of one emotion (--emotion, default neutral)\n"
     "from measured curves (CSV: time and any of ULH LLH JAW LW UP LP LC in mm)\n"
     "and their phone labels, one pair of files per recording, as the paper\n"
     "does: for a vowel the apex and the two points halfway to its edges, for\n"
     "a consonant its extremum in each vowel context; tokens are averaged.\n"
     "Writes a complete database (-o, default standard output) or puts the\n"
     "emotion into an existing one (--merge). Visemes, rules and whatever the\n"
     "recordings lack come from --base; a coverage report says what was\n"
     "filled and how. Reference: docs/CLI.md, docs/EVALUATION.md.\n"},
    {"evaluate", CLI_CMD_EVALUATE, cli_cmd_evaluate,
     "[OPTIONS] CURVES LABELS [CURVES LABELS...] [--json FILE] [--svg FILE]",
     "compare generated lip curves with measured ones",
     "Generates the curves of the labelled phonemes with their measured\n"
     "durations and compares them with the measured curves, per parameter\n"
     "present and for the lip opening (ULH + LLH): Pearson r, RMSE, bias and\n"
     "the best lag, after removing the measured rest offset; one pair of\n"
     "files per recording, and a summary over the recordings. Prints a table\n"
     "(-o FILE, default standard output); --json and --svg also write the\n"
     "results and figures of measured against generated curves with the\n"
     "segmentation. --no-coarticulation gives the baseline without the rules.\n"},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

const char *cli_command_name(int id)
{
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (commands[i].id == id)
            return commands[i].name;
    return "?";
}

int cli_command_at(int i, int *id, const char **name, const char **usage,
                   const char **summary)
{
    if (i < 0 || (size_t)i >= NCOMMANDS)
        return -1;
    *id = commands[i].id;
    *name = commands[i].name;
    *usage = commands[i].usage;
    *summary = commands[i].summary;
    return 0;
}

const char *cli_command_about(int id)
{
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (commands[i].id == id)
            return commands[i].about;
    return "";
}

static void print_version(void)
{
    printf("emolip %s\n", emolip_version_string());
    printf("database format %d (reads %d to %d), language table format %d, "
           "emotion format %d\n",
           emolip_db_format_version_supported(),
           EMOLIP_DB_FORMAT_MIN_COMPATIBLE, EMOLIP_DB_FORMAT_VERSION,
           EMOLIP_LANG_FORMAT_VERSION, EMOLIP_EMOTION_FORMAT_VERSION);
}

static void print_program_help(FILE *f)
{
    fputs("Usage: emolip COMMAND [OPTIONS] [ARGS...]\n"
          "\n"
          "Expressive, emotional lip movement for talking virtual characters:\n"
          "phonemes with durations in, MPEG-4 facial animation parameters out\n"
          "(the Greta lip model of Bevacqua and Pelachaud).\n"
          "\n"
          "Commands:\n",
          f);
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %-10s%s\n", commands[i].name, commands[i].summary);
    fputs("\n"
          "Options:\n"
          "  -h, --help     show this help and exit\n"
          "  --version      show the version and exit\n"
          "\n"
          "'emolip COMMAND --help' describes a command and its options.\n"
          "\n"
          "Examples:\n"
          "  emolip say --lang it --emotion joy -o mostra.fap mostra\n"
          "  emolip synth --format csv utterance.TextGrid\n"
          "  emolip listen --text 'good morning' -o take1.fap take1.wav\n"
          "  emolip say --engine espeak-ng --lang de -o hallo.fap 'Guten Tag'\n"
          "  emolip plot --compare joy aba.segs -o aba.svg\n"
          "  emolip render --compare joy --html mamma.html mamma.segs\n"
          "\n"
          "Exit status: 0 success, 1 runtime failure, 2 bad usage or input\n"
          "(and, with --strict, any warning).\n"
          "Reference: docs/CLI.md and emolip(1).\n",
          f);
}

static void print_command_help(const command *c)
{
    printf("Usage: emolip %s %s\n\n%s\nOptions:\n", c->name, c->usage, c->about);
    cli_print_options(stdout, c->id);
}

static const command *find_command(const char *name)
{
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

static int flush_stdout(int status)
{
    if (fflush(stdout) != 0 || ferror(stdout))
        return status == CLI_EXIT_OK ? CLI_EXIT_FAIL : status;
    return status;
}

int main(int argc, char **argv)
{
    cli_memory_init();
    if (argc < 2) {
        print_program_help(stderr);
        return CLI_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        print_program_help(stdout);
        return flush_stdout(CLI_EXIT_OK);
    }
    if (strcmp(name, "--version") == 0 || strcmp(name, "-V") == 0) {
        print_version();
        return flush_stdout(CLI_EXIT_OK);
    }
    if (strcmp(name, "help") == 0) {
        const command *c = argc > 2 ? find_command(argv[2]) : NULL;
        if (argc > 2 && !c)
            return cli_error(CLI_EXIT_USAGE, "no command '%s'", argv[2]);
        if (c)
            print_command_help(c);
        else
            print_program_help(stdout);
        return flush_stdout(CLI_EXIT_OK);
    }
    if (strcmp(name, "completion") == 0 || strcmp(name, "manual") == 0)
        return flush_stdout(cli_cmd_generate(name, argc - 2, argv + 2));
    const command *c = find_command(name);
    if (!c) {
        cli_error(CLI_EXIT_USAGE, "'%s' is not a command", name);
        fputs("Try 'emolip --help'.\n", stderr);
        return CLI_EXIT_USAGE;
    }
    cli_opts o;
    int rc = cli_parse_options(&o, c->id, argc - 2, argv + 2);
    if (rc == CLI_EXIT_OK && o.help) {
        print_command_help(c);
        rc = flush_stdout(CLI_EXIT_OK);
    } else if (rc == CLI_EXIT_OK) {
        rc = flush_stdout(cli_strict_status(c->run(&o)));
    }
    free(o.args);
    return rc;
}
