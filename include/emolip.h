/*
 * emolip.h: the public interface of emolip, an engine for expressive, emotional
 * lip movement of talking virtual characters.
 *
 * This header is the whole contract; its comments are the API reference.
 *
 * Pipeline: phonemes with durations go into a session; the session looks each
 * phoneme up in a language table (phoneme -> viseme), takes the viseme's target
 * points from the database for the session's emotion, applies coarticulation,
 * speech rate and the expressivity qualifiers, joins the targets with cubic
 * Hermite curves, turns the seven labial parameters into MPEG-4 facial
 * animation parameters (FAPs) with the correlation rules, and hands out frames.
 *
 * Conventions
 * - Fallible functions return int: EMOLIP_OK (0), a positive signal
 *   (EMOLIP_AGAIN, EMOLIP_DONE) or a negative error (EMOLIP_ERR_*).
 * - Output parameters come first. Handles are opaque; every _free(NULL) is
 *   harmless.
 * - Inputs are borrowed for the duration of the call unless a comment says a
 *   pointer is kept. The library never hands out memory for the caller to
 *   free: outputs go into caller buffers or stay owned by a handle.
 * - Loaders, which have no handle yet, write "file:line: message" into a
 *   caller-owned buffer (err, errcap; either may be NULL/0). Sessions keep
 *   their last error text on the handle.
 * - There is no global mutable state. Loaded databases, language tables and
 *   emotions are immutable and may be used from any number of threads at
 *   once. A session belongs to one thread at a time.
 * - The library never prints, never exits and never aborts.
 *
 * Units: time in seconds, labial parameters in millimetres as displacements
 * from the rest position (lips lightly closed), FAP values in FAP units.
 */
#ifndef EMOLIP_H
#define EMOLIP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(EMOLIP_SHARED_BUILD)
#define EMOLIP_API __declspec(dllexport)
#elif defined(_WIN32) && defined(EMOLIP_SHARED)
#define EMOLIP_API __declspec(dllimport)
#elif defined(__GNUC__)
#define EMOLIP_API __attribute__((visibility("default")))
#else
#define EMOLIP_API
#endif

/* ------------------------------------------------------------------------ */
/* Versions                                                                 */
/* ------------------------------------------------------------------------ */

#define EMOLIP_VERSION_MAJOR 0
#define EMOLIP_VERSION_MINOR 2
#define EMOLIP_VERSION_PATCH 0
#define EMOLIP_VERSION_STRING "0.2.0"
/* MAJOR * 10000 + MINOR * 100 + PATCH */
#define EMOLIP_VERSION_NUMBER 200

/* Version of the database text format this library writes and reads best;
 * it reads every version from EMOLIP_DB_FORMAT_MIN_COMPATIBLE up to it. */
#define EMOLIP_DB_FORMAT_VERSION 2
#define EMOLIP_DB_FORMAT_MIN_COMPATIBLE 1
/* Version of the language-table and emotion-matrix text formats. */
#define EMOLIP_LANG_FORMAT_VERSION 2
#define EMOLIP_EMOTION_FORMAT_VERSION 1

/* The library's version as EMOLIP_VERSION_NUMBER and as a string. These
 * answer for the library that is linked, which may differ from the header. */
EMOLIP_API int emolip_version_number(void);
EMOLIP_API const char *emolip_version_string(void);
/* The highest database format version the linked library reads. */
EMOLIP_API int emolip_db_format_version_supported(void);

/* ------------------------------------------------------------------------ */
/* Status codes                                                             */
/* ------------------------------------------------------------------------ */

/* One list makes the enum and emolip_status_str(). Values are pinned. */
#define EMOLIP_STATUS_LIST(X)                                                \
    X(OK, 0, "ok")                                                           \
    X(AGAIN, 1, "no frame is ready: push more phonemes or finish")           \
    X(DONE, 2, "the stream has ended: every frame has been pulled")          \
    X(ERR_ARG, -1, "invalid argument")                                       \
    X(ERR_NOMEM, -2, "out of memory")                                        \
    X(ERR_IO, -3, "cannot read or write a file")                             \
    X(ERR_PARSE, -4, "malformed input")                                      \
    X(ERR_VERSION, -5, "unsupported format version")                         \
    X(ERR_RANGE, -6, "value out of range")                                   \
    X(ERR_NOT_FOUND, -7, "no such name")                                     \
    X(ERR_STATE, -8, "call not allowed in the current state")                \
    X(ERR_LIMIT, -9, "a documented size limit was exceeded")                 \
    X(ERR_BUFFER, -10, "the output buffer is too small")

typedef enum emolip_status {
#define EMOLIP_STATUS_ENUM_(name, value, text) EMOLIP_##name = value,
    EMOLIP_STATUS_LIST(EMOLIP_STATUS_ENUM_)
#undef EMOLIP_STATUS_ENUM_
    EMOLIP_STATUS_MIN_ = -10
} emolip_status;

/* A static, never-NULL English text for a status code ("unknown status" for
 * a value outside the list). */
EMOLIP_API const char *emolip_status_str(int status);

/* ------------------------------------------------------------------------ */
/* Fixed vocabularies                                                       */
/* ------------------------------------------------------------------------ */

/* The seven labial parameters, in the order of every array of seven. */
typedef enum emolip_lip {
    EMOLIP_LIP_ULH = 0, /* upper lip height: + raised (mouth opens) */
    EMOLIP_LIP_LLH = 1, /* lower lip height: + lowered (mouth opens) */
    EMOLIP_LIP_JAW = 2, /* jaw opening: + lowered */
    EMOLIP_LIP_LW = 3,  /* lip width: + corners apart (spread) */
    EMOLIP_LIP_UP = 4,  /* upper lip protrusion: + forward */
    EMOLIP_LIP_LP = 5,  /* lower lip protrusion: + forward */
    EMOLIP_LIP_LC = 6,  /* lip corners: + raised */
    EMOLIP_NLIPS = 7
} emolip_lip;

/* The recorded emotions, in the row order of every emotion matrix. */
typedef enum emolip_emotion_id {
    EMOLIP_EMOTION_NEUTRAL = 0,
    EMOLIP_EMOTION_JOY = 1,
    EMOLIP_EMOTION_SURPRISE = 2,
    EMOLIP_EMOTION_FEAR = 3,
    EMOLIP_EMOTION_ANGER = 4,
    EMOLIP_EMOTION_DISGUST = 5,
    EMOLIP_EMOTION_SADNESS = 6,
    EMOLIP_NEMOTIONS = 7
} emolip_emotion_id;

/* What a phoneme or viseme is. */
typedef enum emolip_kind {
    EMOLIP_KIND_PAUSE = 0,
    EMOLIP_KIND_VOWEL = 1,
    EMOLIP_KIND_CONSONANT = 2
} emolip_kind;

/* Where a lookup's viseme came from. */
typedef enum emolip_source {
    EMOLIP_SOURCE_TABLE = 0,   /* the table names a viseme the database has */
    EMOLIP_SOURCE_NEAREST = 1, /* nearest database viseme by the features */
    EMOLIP_SOURCE_UNKNOWN = 2  /* symbol not in the table: its default entry */
} emolip_source;

/* Stress given with a pushed phoneme. */
typedef enum emolip_stress {
    EMOLIP_STRESS_AUTO = -1, /* as the table says (a1, AH0 ...); else stressed */
    EMOLIP_STRESS_NO = 0,
    EMOLIP_STRESS_YES = 1
} emolip_stress;

/* Sizes of fixed arrays. */
enum {
    EMOLIP_NFAPS = 68,        /* FAP 1..68 live at index 0..67 */
    EMOLIP_MAX_TARGETS = 6,   /* target points per parameter per phoneme */
    EMOLIP_MAX_SYMBOL = 32    /* bytes of a phoneme symbol, with its NUL */
};

/* Static names: "ULH" ... "LC", "neutral" ... "sadness"; NULL when out of
 * range. emolip_emotion_id_find returns the id of a name in any ASCII
 * letter case ("Joy" is joy), or EMOLIP_ERR_NOT_FOUND. */
EMOLIP_API const char *emolip_lip_name(int lip);
EMOLIP_API const char *emolip_emotion_id_name(int emotion);
EMOLIP_API int emolip_emotion_id_find(const char *name);

/* ------------------------------------------------------------------------ */
/* Data files: where the shipped and the user's data are                    */
/* ------------------------------------------------------------------------ */

/* One search, the same for every program (the command line, Python, Rust,
 * a C program), so that a name such as "it" or "light-joy" finds the same
 * file everywhere.
 *
 * The shipped data directory is the first of these that holds a database
 * (default.emodb; data/default.emodb in a source tree):
 *   1. $EMOLIP_DATA_DIR when set, whatever it holds (an explicit choice);
 *   2. relative to the library's own file, or to the program's, as CMake
 *      installs them (PREFIX/lib and PREFIX/bin beside PREFIX/share/emolip),
 *      so that an installed tree still finds its data once moved;
 *   3. the data directory the library was configured with;
 *   4. the source tree the library was built from.
 * Named data is looked for along a search path: each directory of
 * $EMOLIP_PATH (':'-separated, ';' on Windows), then the user's data
 * directory ($XDG_DATA_HOME/emolip, else $HOME/.local/share/emolip;
 * %APPDATA%\emolip on Windows), then the shipped data directory. In each
 * directory a file is found in the installed layout (lang_tables/NAME.tsv,
 * emotions/NAME.emo, rigs/NAME.rig, NAME.emodb), in a source tree's
 * (data/emotions/ ...), or directly in the directory (NAME.tsv), and its name
 * matches in any ASCII letter case ("EN" finds en.tsv). A user's file
 * shadows a shipped one of the same name.
 *
 * The functions write their answer as snprintf does: cap bytes, truncated
 * and NUL-terminated when it does not fit, *len (may be NULL) the length of
 * the whole answer without its NUL (cap 0 with buf NULL sizes it), and
 * EMOLIP_ERR_BUFFER when cap <= that length. They read the environment and
 * the file system at every call, keep nothing, and may be called from any
 * thread (while no thread changes the environment). */

/* Kinds of named data. */
typedef enum emolip_data_kind {
    EMOLIP_DATA_DB = 1,      /* viseme databases: NAME.emodb ("default") */
    EMOLIP_DATA_LANG = 2,    /* language tables: lang_tables/NAME.tsv */
    EMOLIP_DATA_EMOTION = 3, /* emotion matrices: emotions/NAME.emo */
    EMOLIP_DATA_RIG = 4      /* rig descriptions: rigs/NAME.rig */
} emolip_data_kind;

/* The shipped data directory (see above). EMOLIP_ERR_NOT_FOUND, with "",
 * when none holds a database. */
EMOLIP_API int emolip_data_dir(char *buf, size_t cap, size_t *len);
/* The directories of the search path, in order, separated by '\n' (those
 * that do not exist too, so that a message can say where to put a file). */
EMOLIP_API int emolip_data_path(char *buf, size_t cap, size_t *len);
/* The file of the given kind named name ("it", "EN", "light-joy", "arkit",
 * "default"; a name with its extension, "it.tsv", is the same name): the
 * first along the search path. ERR_ARG for an unknown kind or a name that
 * is not one token of letters, digits, '.', '_' and '-' (a path is not a
 * name: load it directly); ERR_NOT_FOUND when no directory has it. */
EMOLIP_API int emolip_data_find(int kind, const char *name, char *buf, size_t cap,
                                size_t *len);
/* The names of every file of the kind along the search path (without their
 * extension, each once, the first spelling met), sorted, separated by '\n';
 * "" for none. */
EMOLIP_API int emolip_data_list(int kind, char *buf, size_t cap, size_t *len);

/* ------------------------------------------------------------------------ */
/* Viseme database                                                          */
/* ------------------------------------------------------------------------ */

/* A loaded viseme database: the target points of every viseme for each
 * recorded emotion, the reference durations, and every constant of the
 * model's rules (see data/FORMAT.md). Immutable once loaded; any number of
 * sessions on any threads may use one database at once. */
typedef struct emolip_db emolip_db;

/* Loads a database from a file. On success *out is a new database (free it
 * with emolip_db_free) and EMOLIP_OK is returned; on failure *out is NULL,
 * a negative status is returned and err holds "file:line: message". */
EMOLIP_API int emolip_db_load(emolip_db **out, const char *path, char *err,
                              size_t errcap);
/* Loads a database from len bytes of text (need not be NUL-terminated).
 * source_name (may be NULL: "<memory>") is used in error messages. */
EMOLIP_API int emolip_db_load_mem(emolip_db **out, const char *data, size_t len,
                                  const char *source_name, char *err,
                                  size_t errcap);
/* Frees a database. No session may still use it. NULL is harmless. */
EMOLIP_API void emolip_db_free(emolip_db *db);

/* Introspection. Strings are owned by the database and live as long as it;
 * they are NULL, and counts negative, for a NULL or out-of-range argument.
 * The functions with output pointers require them all and return ERR_ARG
 * for a NULL one, ERR_RANGE for a number out of range, ERR_NOT_FOUND for an
 * emotion the database lacks. */
EMOLIP_API int emolip_db_format_version(const emolip_db *db);
EMOLIP_API const char *emolip_db_name(const emolip_db *db);
/* Where the data came from (how it was recorded or generated), as text. */
EMOLIP_API const char *emolip_db_provenance(const emolip_db *db);
/* 1 if the database holds targets for the recorded emotion, else 0. */
EMOLIP_API int emolip_db_has_emotion(const emolip_db *db, int emotion);
/* Visemes are numbered 0 .. count-1. */
EMOLIP_API int emolip_db_viseme_count(const emolip_db *db);
EMOLIP_API const char *emolip_db_viseme_name(const emolip_db *db, int viseme);
/* EMOLIP_KIND_VOWEL or EMOLIP_KIND_CONSONANT; negative if out of range. */
EMOLIP_API int emolip_db_viseme_kind(const emolip_db *db, int viseme);
/* The viseme's number, or EMOLIP_ERR_NOT_FOUND. */
EMOLIP_API int emolip_db_viseme_find(const emolip_db *db, const char *name);
/* Vowel contexts of the consonants (the /aCa/ ... /uCu/ recordings): their
 * count, and the vowel viseme of context c. */
EMOLIP_API int emolip_db_context_count(const emolip_db *db);
EMOLIP_API int emolip_db_context_viseme(const emolip_db *db, int context);
/* Number of target points per parameter of a viseme: 3 for a vowel
 * (P1 the apex, P2 before it, P3 after it), 1 for a consonant. */
EMOLIP_API int emolip_db_viseme_points(const emolip_db *db, int viseme);
/* One recorded target point. slot is the stress for a vowel (0 unstressed,
 * 1 stressed) and the context number for a consonant; point is 0 for P1,
 * 1 for P2, 2 for P3. *time is a fraction of the phoneme's duration,
 * *value is in mm. */
EMOLIP_API int emolip_db_target(const emolip_db *db, int emotion, int viseme,
                                int slot, int lip, int point, double *time,
                                double *value);
/* Reference duration (seconds) of a viseme in a slot, as recorded. */
EMOLIP_API int emolip_db_duration(const emolip_db *db, int emotion, int viseme,
                                  int slot, double *seconds);
/* The face's default FAPU distances in mm: MNS0, MW0, ENS0. */
EMOLIP_API int emolip_db_default_fapu(const emolip_db *db, double *mns0,
                                      double *mw0, double *ens0);

/* Writes db as .emodb text (data/FORMAT.md, "The text the library writes")
 * into buf, as snprintf does: cap bytes, truncated and NUL-terminated when
 * it does not fit; *len (may be NULL) is the length the whole text needs
 * without its NUL, so a call with cap 0 (buf may then be NULL) sizes the
 * buffer. Returns EMOLIP_OK, or EMOLIP_ERR_BUFFER if cap <= that length.
 * Every part is written: header, visemes and contexts, every rule, every
 * emotion present; numbers as the shortest decimals that read back as the
 * same doubles, with "." whatever the C locale. Loading the text gives a
 * database with the same values, whose text is the same bytes. comment (may
 * be NULL) is written first, each of its lines as a "# " comment line; it
 * must be valid UTF-8 with lines of at most 4000 bytes (ERR_ARG). db is
 * borrowed for the call; any thread, as for every const database call. */
EMOLIP_API int emolip_db_write(const emolip_db *db, const char *comment,
                               char *buf, size_t cap, size_t *len);

/* ------------------------------------------------------------------------ */
/* Language tables                                                          */
/* ------------------------------------------------------------------------ */

/* A phoneme-to-viseme conversion table for one language or phone set (see
 * lang_tables/FORMAT.md). Immutable once loaded; shareable across threads. */
typedef struct emolip_lang emolip_lang;

/* The answer of a lookup: a pause, or one or two database visemes. */
typedef struct emolip_lookup {
    int32_t kind;       /* emolip_kind of the symbol */
    int32_t source;     /* emolip_source */
    int32_t nvisemes;   /* 0 for a pause, else 1 or 2 */
    int32_t viseme[2];  /* database viseme numbers; -1 where unused */
    int32_t stress;     /* 1 or 0 as the table says, -1 if it says nothing */
    double split;       /* fraction of the duration given to viseme[0] */
} emolip_lookup;

/* Loaders, as for the database. */
EMOLIP_API int emolip_lang_load(emolip_lang **out, const char *path, char *err,
                                size_t errcap);
EMOLIP_API int emolip_lang_load_mem(emolip_lang **out, const char *data,
                                    size_t len, const char *source_name,
                                    char *err, size_t errcap);
EMOLIP_API void emolip_lang_free(emolip_lang *lang);
/* The table's name ("it", "en" ...) and its phone-set description. */
EMOLIP_API const char *emolip_lang_name(const emolip_lang *lang);
EMOLIP_API const char *emolip_lang_phoneset(const emolip_lang *lang);
/* Symbols are numbered 0 .. count-1, in file order. */
EMOLIP_API int emolip_lang_symbol_count(const emolip_lang *lang);
EMOLIP_API const char *emolip_lang_symbol(const emolip_lang *lang, int index);
/* Looks symbol up for database db. A symbol the table lists, whose visemes
 * db has, gives EMOLIP_SOURCE_TABLE; one whose viseme db lacks gives the
 * nearest db viseme by the symbol's features (EMOLIP_SOURCE_NEAREST); one
 * the table does not list gives the table's default entry
 * (EMOLIP_SOURCE_UNKNOWN; under a 'marks' rule a symbol is first read
 * without its marks, which finds a listed entry, and then as its first two
 * or first character, a guess that is still EMOLIP_SOURCE_UNKNOWN). All three return EMOLIP_OK. Errors: ERR_ARG for
 * a NULL argument, ERR_NOT_FOUND if db has no viseme at all of the kind the
 * symbol needs. out->split is 1 unless there are two visemes; a stress digit
 * (strip-stress tables) applies to vowels only. */
EMOLIP_API int emolip_lang_lookup(const emolip_lang *lang, const emolip_db *db,
                                  const char *symbol, emolip_lookup *out);
/* The table's pause symbol: its first entry of kind pause ("#" in Italian,
 * "pau" in English), owned by the table; NULL for a table without one (or a
 * NULL table). */
EMOLIP_API const char *emolip_lang_pause_symbol(const emolip_lang *lang);
/* The symbol to push for a label's symbol: the table's pause symbol for ""
 * (a silence a reader added) and for a silence spelled as other phone sets
 * do that the table does not list ("sil", "sp", "pau", "#", "_", "h#",
 * "<sil>", "silence"; the pause and noise labels MAUS's "<p:>", "<p>",
 * "<nib>", "<usb>", Buckeye's "{B_TRANS}", "{E_TRANS}", "IVER",
 * "VOCNOISE", "NOISE", "LAUGH", TIMIT's "epi"; any case); otherwise
 * symbol itself. A table without a
 * pause leaves every symbol as it is, and gives "#" for "" (looked up as
 * any symbol). The answer is symbol, static, or owned by the table; NULL
 * for a NULL argument. The database builder and the evaluation push labels
 * through the same rule. */
EMOLIP_API const char *emolip_lang_symbol_for(const emolip_lang *lang,
                                              const char *symbol);
/* The table's entry that symbol is read as, written into buf as
 * emolip_data_find writes (cap bytes, *len the whole length, ERR_BUFFER
 * when it does not fit): symbol as written (its case folded under
 * fold-case), without a stress digit (strip-stress), or by the table's
 * marks rule (lang_tables/FORMAT.md, "Marks": under 'marks ipa' a t with
 * the aspiration mark U+02B0 is read as t, a with the length mark U+02D0
 * as a, a tie bar U+0361 is dropped). EMOLIP_ERR_NOT_FOUND, with "",
 * when the table does not list it (a lookup then gives the default
 * entry); ERR_ARG for a NULL lang or symbol. Any thread. */
EMOLIP_API int emolip_lang_match(const emolip_lang *lang, const char *symbol,
                                 char *buf, size_t cap, size_t *len);
/* Chooses, for a language name ("en", "it", "fr" ...) and the symbols of
 * an utterance, the table that explains them best: among the tables along
 * the data search (emolip_data_list) named lang_name itself or
 * lang_name-SOMETHING ("en", "en-sampa", "en-ipa" ...), the one that lists
 * the largest share of the symbols that are not silences (read as
 * emolip_lang_match reads them, without its two- and one-character
 * guesses, and by the marks rule only a symbol that has such marks: an
 * IPA table does not know Festival's "a1" for dropping a digit); between tables that know as many, the one that knows more of
 * them in its own letter case (SAMPA's "V" is en-sampa's, not en's "v"
 * folded); then the table named lang_name, then the others in the order
 * of their names. Writes the chosen table's name into buf as
 * emolip_data_find writes; *known_fraction (may be NULL) is its share,
 * 0 to 1 (1 with only silences). With n 0 the first in that order is
 * chosen. A table that does not load is passed over. ERR_ARG for a
 * lang_name that is not a name or a NULL symbols with n > 0 (a NULL
 * symbol is skipped); ERR_NOT_FOUND when no table of that name or family
 * loads. Reads the tables at each call and keeps nothing; any thread. */
EMOLIP_API int emolip_lang_choose(const char *lang_name, const char *const *symbols,
                                  size_t n, char *buf, size_t cap,
                                  double *known_fraction);
/* How well table lang explains symbols, as emolip_lang_choose weighs it:
 * *known_fraction the share of the symbols that are not silences that it
 * lists (as emolip_lang_choose counts them; 1 with only silences, 0 with
 * none), *as_written_fraction the share it lists in their own letter case
 * (either may be NULL). A NULL symbol is skipped. ERR_ARG for a NULL lang,
 * or NULL symbols with n > 0. Any thread. */
EMOLIP_API int emolip_lang_coverage(const emolip_lang *lang, const char *const *symbols,
                                    size_t n, double *known_fraction,
                                    double *as_written_fraction);

/* ------------------------------------------------------------------------ */
/* Emotions                                                                 */
/* ------------------------------------------------------------------------ */

/* An emotion: a 7x7 matrix, rows the recorded emotions (emolip_emotion_id
 * order), columns the labial parameters (emolip_lip order). The targets of
 * an emotion are, per parameter p, sum over rows e of M[e][p] * target_e[p].
 * A recorded emotion is the matrix with a single row of ones. */
typedef struct emolip_emotion emolip_emotion;

/* A recorded emotion by id (ERR_RANGE outside 0..6), or by name ("neutral"
 * ... "sadness", any case; ERR_NOT_FOUND for another). */
EMOLIP_API int emolip_emotion_recorded(emolip_emotion **out, int emotion);
EMOLIP_API int emolip_emotion_from_name(emolip_emotion **out, const char *name);
/* A new emotion from matrix[row * 7 + column]. Every value must lie in
 * -10..10 and every column must sum to 1 (within 1e-6); err names the first
 * column that does not. name (may be NULL: "custom") is copied. */
EMOLIP_API int emolip_emotion_from_matrix(emolip_emotion **out,
                                          const char *name,
                                          const double matrix[49], char *err,
                                          size_t errcap);
/* Loads a matrix file (data/FORMAT.md, "Emotion matrices"). */
EMOLIP_API int emolip_emotion_load(emolip_emotion **out, const char *path,
                                   char *err, size_t errcap);
EMOLIP_API int emolip_emotion_load_mem(emolip_emotion **out, const char *data,
                                       size_t len, const char *source_name,
                                       char *err, size_t errcap);
EMOLIP_API void emolip_emotion_free(emolip_emotion *emotion);
EMOLIP_API const char *emolip_emotion_name(const emolip_emotion *emotion);
/* Copies the matrix into out[row * 7 + column]. */
EMOLIP_API int emolip_emotion_matrix(const emolip_emotion *emotion,
                                     double out[49]);

/* ------------------------------------------------------------------------ */
/* Sessions                                                                 */
/* ------------------------------------------------------------------------ */

/* One utterance stream: phonemes are pushed in, frames are pulled out. */
typedef struct emolip_session emolip_session;

/* A phoneme for emolip_session_push_n. */
typedef struct emolip_phoneme {
    const char *symbol; /* NUL-terminated, borrowed for the call */
    double duration;    /* seconds, finite, >= 0 and <= 60 */
    int32_t stress;     /* emolip_stress */
    int32_t reserved;   /* set to 0 */
} emolip_phoneme;

/* One animation frame. */
typedef struct emolip_frame {
    int64_t index;           /* frame number, from 0 */
    double time;             /* seconds: index / fps */
    int64_t phoneme;         /* phoneme (push order) sounding at time, or -1 */
    double lip[EMOLIP_NLIPS];   /* labial parameters in mm */
    int32_t fap[EMOLIP_NFAPS];  /* FAP n at fap[n - 1], FAP units */
    uint8_t mask[EMOLIP_NFAPS]; /* 1 where the engine drives FAP n */
    uint8_t reserved[4];
} emolip_frame;

/* What the model made of one phoneme (see EMOLIP_PARAM_INFO). */
typedef struct emolip_phoneme_info {
    int64_t index;        /* push order, from 0 */
    double start;         /* seconds from the start of the utterance */
    double duration;      /* seconds */
    char symbol[EMOLIP_MAX_SYMBOL];
    int32_t kind;         /* emolip_kind */
    int32_t source;       /* emolip_source of the lookup */
    int32_t nvisemes;     /* 0 (pause), 1 or 2 */
    int32_t viseme[2];    /* database viseme numbers, -1 where unused */
    int32_t stressed;     /* 1 if the stressed vowel targets were used */
    int32_t context[2];   /* consonant: the vowel visemes whose contexts were
                             mixed (V1 before, V2 after), -1 for none */
    int32_t ntargets;     /* target points per parameter, 0..6 (a vowel has 3,
                             or 1 below the database's vowel-single, or 2 in a
                             diphthong with diphthong-glide; a consonant 1; a
                             pause 1 or 2 rest points) */
    int32_t reserved;
    double k[EMOLIP_NLIPS];  /* consonant: weight of context[0] per parameter
                                (1 - k goes to context[1]); NaN otherwise */
    double rate_factor;      /* speech-rate factor applied (1 = full targets) */
    double target_time[EMOLIP_NLIPS][EMOLIP_MAX_TARGETS];  /* seconds, where
                                the curve passes: the acoustic time less the
                                lead (EMOLIP_PARAM_LEAD) */
    double target_value[EMOLIP_NLIPS][EMOLIP_MAX_TARGETS]; /* mm, the final
                                value the curve passes through (after rate,
                                articulation, inertia and tension) */
} emolip_phoneme_info;

/* Sizes of the plain structs, for bindings to check their layouts. */
EMOLIP_API size_t emolip_frame_size(void);
EMOLIP_API size_t emolip_phoneme_size(void);
EMOLIP_API size_t emolip_phoneme_info_size(void);
EMOLIP_API size_t emolip_lookup_size(void);
EMOLIP_API size_t emolip_score_size(void); /* below, with the evaluation */

/* Session settings, set with emolip_session_set. Most hold for a whole
 * utterance: they are set before the first push (or after
 * emolip_session_reset), and refused with EMOLIP_ERR_STATE afterwards. The
 * emotion (also emolip_session_set_emotion), tension, articulation, rate and
 * transition may change between pushes, until emolip_session_finish: see
 * "Settings that change while the agent speaks" below. */
typedef enum emolip_param {
    EMOLIP_PARAM_FPS = 1,          /* frames per second, 1..1000; 25 */
    EMOLIP_PARAM_EMOTION = 2,      /* a recorded emotion id; neutral (0) */
    EMOLIP_PARAM_TENSION = 3,      /* -1 light .. 0 normal .. 1 strong; 0 */
    EMOLIP_PARAM_ARTICULATION = 4, /* -1 hypo .. 0 medium .. 1 hyper; 0 */
    EMOLIP_PARAM_RATE = 5,         /* 0: speech rate from the durations;
                                      r > 0 (0.1..10): r times the reference
                                      rate for every phoneme; 0 */
    EMOLIP_PARAM_FAPU_MNS0 = 6,    /* mouth-nose separation, mm (1..1000) */
    EMOLIP_PARAM_FAPU_MW0 = 7,     /* mouth width, mm (1..1000) */
    EMOLIP_PARAM_FAPU_ENS0 = 8,    /* eye-nose separation, mm (1..1000) */
    EMOLIP_PARAM_COARTICULATION = 9, /* 1 rules on, 0 each phoneme's own
                                        target only (a baseline); 1 */
    EMOLIP_PARAM_CORRELATION = 10, /* 1 correlation rules on, 0 off; 1 */
    EMOLIP_PARAM_INFO = 11,        /* 1 queue an emolip_phoneme_info per
                                      phoneme for emolip_session_pull_info
                                      (held until pulled: pull as you go);
                                      0 */
    EMOLIP_PARAM_LEAD = 12,        /* seconds by which the visible
                                      articulation leads the phonemes'
                                      acoustic times, 0..EMOLIP_MAX_LEAD_S;
                                      -1: the database's 'lead' rule; -1 */
    EMOLIP_PARAM_TRANSITION = 13   /* seconds over which a change of the
                                      emotion, tension, articulation or rate
                                      blends the old settings into the new,
                                      0..EMOLIP_MAX_TRANSITION_S (0: a switch
                                      at the phoneme boundary);
                                      EMOLIP_DEFAULT_TRANSITION_S */
} emolip_param;

/* The largest lead of the lips over the sound (EMOLIP_PARAM_LEAD and the
 * database's 'lead' rule), in seconds. */
#define EMOLIP_MAX_LEAD_S 0.2

/* Named levels of the qualifiers, for EMOLIP_PARAM_TENSION and
 * EMOLIP_PARAM_ARTICULATION; any value between them is valid. */
typedef enum emolip_level {
    EMOLIP_TENSION_LIGHT = -1,
    EMOLIP_TENSION_NORMAL = 0,
    EMOLIP_TENSION_STRONG = 1,
    EMOLIP_ARTICULATION_HYPO = -1,
    EMOLIP_ARTICULATION_MEDIUM = 0,
    EMOLIP_ARTICULATION_HYPER = 1
} emolip_level;

/* Counters, read with emolip_session_counter. */
typedef enum emolip_counter {
    EMOLIP_COUNT_PHONEMES = 1,  /* phonemes pushed */
    EMOLIP_COUNT_FRAMES = 2,    /* frames pulled */
    EMOLIP_COUNT_NEAREST = 3,   /* lookups answered by the nearest viseme */
    EMOLIP_COUNT_UNKNOWN = 4,   /* symbols the table does not list */
    EMOLIP_COUNT_PENDING = 5,   /* phonemes held back as lookahead */
    EMOLIP_COUNT_TOTAL_FRAMES = 6, /* frames of the whole utterance once
                                     finished; -1 before */
    EMOLIP_COUNT_CHANGES = 7      /* changes of the settings that may change
                                     between pushes, made in this utterance
                                     after its first push (see
                                     emolip_phoneme_settings.change) */
} emolip_counter;

/* Creates a session on a database and a language table. The session keeps
 * both pointers: db and lang must outlive it. */
EMOLIP_API int emolip_session_new(emolip_session **out, const emolip_db *db,
                                  const emolip_lang *lang);
EMOLIP_API void emolip_session_free(emolip_session *s);
/* Starts a new utterance: drops every pending phoneme and frame, keeps the
 * settings. */
EMOLIP_API int emolip_session_reset(emolip_session *s);

/* Settings. ERR_ARG for an unknown param, ERR_RANGE for a value out of its
 * range or not finite, ERR_STATE for a setting that holds for the whole
 * utterance once phonemes have been pushed (the error text says so), and
 * for any setting once the utterance is finished. */
EMOLIP_API int emolip_session_set(emolip_session *s, int param, double value);
EMOLIP_API int emolip_session_get(const emolip_session *s, int param,
                                  double *value);
/* Uses emotion (copied; not kept) for the targets, from the next pushed
 * phoneme on. ERR_NOT_FOUND if it needs a recorded emotion the database
 * lacks; ERR_STATE once the utterance is finished. */
EMOLIP_API int emolip_session_set_emotion(emolip_session *s,
                                          const emolip_emotion *emotion);

/* Pushes one phoneme: its symbol in the table's phone set, its duration in
 * seconds, its stress (emolip_stress). Rejects (ERR_RANGE) a duration that
 * is NaN, infinite, negative or above 60 s, and an utterance longer than
 * EMOLIP_MAX_UTTERANCE_S; (ERR_ARG) an empty or over-long symbol;
 * (ERR_STATE) a push after finish. An unknown symbol is not an error: it
 * falls back (see emolip_lang_lookup), is counted, and
 * emolip_session_last_warning says so. */
EMOLIP_API int emolip_session_push(emolip_session *s, const char *symbol,
                                   double duration, int32_t stress);
/* Pushes n phonemes; stops at the first one rejected. *accepted (may be
 * NULL) is the number pushed. */
EMOLIP_API int emolip_session_push_n(emolip_session *s,
                                     const emolip_phoneme *phonemes, size_t n,
                                     size_t *accepted);
/* Ends the utterance: every frame becomes available. */
EMOLIP_API int emolip_session_finish(emolip_session *s);

/* Pulls the next frame into *out: EMOLIP_OK, or EMOLIP_AGAIN when no frame
 * is ready before more input, or EMOLIP_DONE after the last frame of a
 * finished utterance. A frame is released as soon as no phoneme that may
 * still be pushed can change it. */
EMOLIP_API int emolip_session_pull(emolip_session *s, emolip_frame *out);
/* Pulls up to cap frames into out[0 .. *count - 1]: EMOLIP_OK if *count > 0,
 * otherwise EMOLIP_AGAIN or EMOLIP_DONE. With cap 0 (out may then be NULL)
 * nothing is taken and *count is 0: the answer is what a pull would give
 * now, EMOLIP_OK when a frame is ready (also on a finished session with
 * frames left), EMOLIP_AGAIN when none is, EMOLIP_DONE after the last. */
EMOLIP_API int emolip_session_pull_n(emolip_session *s, emolip_frame *out,
                                     size_t cap, size_t *count);
/* With EMOLIP_PARAM_INFO set to 1: pulls what the model made of the next
 * phoneme whose targets are final (OK, AGAIN or DONE as for frames). */
EMOLIP_API int emolip_session_pull_info(emolip_session *s,
                                        emolip_phoneme_info *out);

/* A counter (emolip_counter); -1 for an unknown one. */
EMOLIP_API int64_t emolip_session_counter(const emolip_session *s, int which);
/* The text of the last error, or "" (owned by the session, valid until the
 * next call on it). */
EMOLIP_API const char *emolip_session_last_error(const emolip_session *s);
/* The text of the last warning (a fallback), or "". */
EMOLIP_API const char *emolip_session_last_warning(const emolip_session *s);

/* Longest utterance a session takes, in seconds of speech (about 10 days);
 * longer streams are split with emolip_session_reset. */
#define EMOLIP_MAX_UTTERANCE_S 1000000.0

/* ------------------------------------------------------------------------ */
/* Measured recordings: databases from them, and the evaluation             */
/* ------------------------------------------------------------------------ */

/* A recording is measured curves and their phone labels, both in memory.
 *
 * Curves: time[0 .. n-1], seconds, finite, strictly increasing, within 0 ..
 * EMOLIP_MAX_UTTERANCE_S, n >= 2; lip[p] points to n values in mm (the
 * model's signs, see docs/EVALUATION.md) of parameter p (emolip_lip order),
 * or is NULL for a parameter not measured; at least one is given; every
 * value finite. All borrowed for the call (copied where kept).
 *
 * Labels: emolip_phoneme[0 .. nlabels-1] laid end to end from time 0, on
 * the curves' clock: label k starts at the sum of the durations before it.
 * A gap is a label of its own (symbol ""). Symbols are the language table's;
 * "" and a silence spelling the table does not list (sil, sp, pau, #, _,
 * h#, <sil>, silence) are pauses; stress EMOLIP_STRESS_AUTO is as the table
 * says. Symbols are borrowed for the call.
 *
 * Curves: the seven parameters, and the lip opening LO = ULH + LLH where
 * both are measured. */
enum {
    EMOLIP_CURVE_LO = 7, /* curve 0..6 is the parameter, 7 the lip opening */
    EMOLIP_NCURVES = 8
};

/* The rest offset of the measured curves: what is subtracted from every
 * sample of each parameter, since the model's curves are displacements
 * from rest (lips lightly closed). */
typedef enum emolip_rest {
    EMOLIP_REST_NONE = 0,     /* nothing: the curves are displacements already */
    EMOLIP_REST_AUTO = 1,     /* PAUSE when a labelled pause holds samples, else
                                 CLOSED, else NONE */
    EMOLIP_REST_PAUSE = 2,    /* the mean over the middle half of a labelled
                                 pause; of those holding samples, the one with
                                 the smallest mean lip opening (else the
                                 first) */
    EMOLIP_REST_INTERVAL = 3, /* the mean over the samples of REST_START ..
                                 REST_END seconds */
    EMOLIP_REST_CLOSED = 4    /* (found by AUTO only) the values at the sample
                                 of smallest lip opening */
} emolip_rest;

/* How a recording reads for the database builder. */
typedef enum emolip_style {
    EMOLIP_STYLE_AUTO = 0,      /* VCV when every stretch between pauses is
                                   vowel, consonant, vowel; else CONTINUOUS */
    EMOLIP_STYLE_VCV = 1,       /* 'VCV items: the first vowel stressed, a
                                   consonant's context the vowel on both sides */
    EMOLIP_STYLE_CONTINUOUS = 2 /* connected speech: every vowel stressed, a
                                   consonant's context the nearest vowel */
} emolip_style;

/* ---- building a database ---- */

/* Reduces measured recordings of one recorded emotion to a viseme database,
 * as the model's section 3 does with its 'VCV recordings (the method, the
 * fills of what no recording covers and the report: docs/EVALUATION.md). */
typedef struct emolip_dbbuild emolip_dbbuild;

/* Settings of a builder (emolip_dbbuild_set), any time before finish. */
typedef enum emolip_build_param {
    EMOLIP_BUILD_STYLE = 101,      /* emolip_style; AUTO */
    EMOLIP_BUILD_REST = 102,       /* emolip_rest NONE, AUTO, PAUSE or
                                      INTERVAL; NONE */
    EMOLIP_BUILD_REST_START = 103, /* seconds, >= 0, for REST_INTERVAL; 0 */
    EMOLIP_BUILD_REST_END = 104    /* seconds, > REST_START; 0 */
} emolip_build_param;

/* A new builder of recorded emotion emotion (0..6). base gives the visemes,
 * contexts, rules and FAP mapping of the result and fills what the
 * recordings miss (its targets of that emotion, else its neutral ones).
 * into (may be NULL) is a database to put the emotion into: the result is
 * into with that emotion added or replaced, its visemes, rules, provenance
 * and other emotions kept; base must then have into's visemes and contexts
 * (base may be into). Without into, the result holds the emotion built and,
 * when that is not neutral, base's neutral. lang maps the labels' symbols.
 * The builder keeps base, into and lang: they must outlive it. On failure
 * *out is NULL and err (errcap bytes; may be NULL/0) says why. */
EMOLIP_API int emolip_dbbuild_new(emolip_dbbuild **out, const emolip_db *base,
                                  const emolip_db *into,
                                  const emolip_lang *lang, int emotion,
                                  char *err, size_t errcap);
EMOLIP_API void emolip_dbbuild_free(emolip_dbbuild *b);
/* ERR_ARG for an unknown param, ERR_RANGE for a value out of range. */
EMOLIP_API int emolip_dbbuild_set(emolip_dbbuild *b, int param, double value);
EMOLIP_API int emolip_dbbuild_get(const emolip_dbbuild *b, int param,
                                  double *value);
/* The result's name: one token (no blank, no '#') of valid UTF-8 of at most
 * 63 bytes; copied. Default: into's name, else "measured". */
EMOLIP_API int emolip_dbbuild_set_name(emolip_dbbuild *b, const char *name);
/* Measures one recording (see "A recording" above) and adds its tokens.
 * source (may be NULL: "recording N") names it in the report, the
 * provenance and messages; copied. Labels whose lookup fell back to another
 * viseme, that reach beyond the samples or hold fewer than 3 samples are
 * not measured (counted in the report). Errors: ERR_ARG, ERR_RANGE for
 * malformed curves or labels, ERR_NOT_FOUND for a rest that finds no
 * samples, ERR_NOMEM; the text is emolip_dbbuild_last_error. */
EMOLIP_API int emolip_dbbuild_add(emolip_dbbuild *b, const char *source,
                                  const double *time, size_t n,
                                  const double *const lip[EMOLIP_NLIPS],
                                  const emolip_phoneme *labels, size_t nlabels);
/* The database of the recordings added so far, in *out (a new database,
 * like a loaded one: free it with emolip_db_free; it does not depend on
 * the builder). Averages, fills and the report are made here; more
 * recordings may be added and finish called again. ERR_NOT_FOUND when no
 * phoneme could be measured. */
EMOLIP_API int emolip_dbbuild_finish(emolip_dbbuild *b, emolip_db **out);
/* The coverage report of the last finish, as text ("" before): the
 * recordings and their styles, the parameters measured and those taken
 * from base, the phonemes used and left out, tokens per vowel and
 * consonant, every target filled and how, the speaker scales. Owned by the
 * builder, valid until the next call on it. */
EMOLIP_API const char *emolip_dbbuild_report(const emolip_dbbuild *b);
/* The last error, and the last warning of add (a style forced on a
 * recording that does not fit it), or "". Owned by the builder, valid until
 * the next call on it. A builder belongs to one thread at a time. */
EMOLIP_API const char *emolip_dbbuild_last_error(const emolip_dbbuild *b);
EMOLIP_API const char *emolip_dbbuild_last_warning(const emolip_dbbuild *b);

/* ---- scoring curves ---- */

/* How close a generated curve comes to a measured one, over the samples
 * compared. */
typedef struct emolip_score {
    int64_t n;          /* samples compared */
    int64_t recordings; /* 1; in a summary, the recordings with this curve */
    double r;           /* Pearson's r at lag 0; NaN when either curve is
                           constant */
    double rmse;        /* root mean square of measured - generated, mm */
    double bias;        /* mean of measured - generated, mm */
    double measured_mean, generated_mean; /* mm */
    double measured_min, measured_max;    /* mm */
    double generated_min, generated_max;  /* mm */
    double lag;         /* the best lag, s: the shift of the generated curve
                           that maximises r within the lag window; positive
                           when the generated curve runs later than the
                           measured one (it matches best moved earlier); NaN
                           with r */
    double lag_r;       /* r at that lag */
} emolip_score;

/* Scores generated[0 .. gen_n-1] at gen_time[] (strictly increasing; linear
 * between samples, held beyond the first and last) against measured[0 ..
 * n-1] at time[] (strictly increasing, n >= 2). The lags tried are k *
 * lag_step for every whole k with |k * lag_step| <= lag_max (0..10 s; 0:
 * lag 0 only; lag_step > 0, at most 1000 steps each way, else ERR_LIMIT):
 * at lag L the generated curve's value at t + L meets the measured value at
 * t, so L > 0 when the generated curve runs late. The best is the highest
 * r, the smallest |L| on a tie (then the negative). ERR_ARG for NULL or non-finite input, ERR_RANGE for times out
 * of order, n < 2 or gen_n < 1. Any thread. */
EMOLIP_API int emolip_curves_score(emolip_score *out, const double *time,
                                   const double *measured, size_t n,
                                   const double *gen_time,
                                   const double *generated, size_t gen_n,
                                   double lag_max, double lag_step);

/* ---- the evaluation: generated against measured ---- */

/* Runs the labelled phonemes of a recording through a session, with their
 * durations, and scores the generated curves against the measured ones
 * (the model's section 6; docs/EVALUATION.md). Keeps the scores of the last
 * run and a summary over every run since it was made or reset. */
typedef struct emolip_eval emolip_eval;

typedef enum emolip_span {
    EMOLIP_SPAN_SPEECH = 0, /* from the start of the first label that is not
                               a pause to the end of the last one */
    EMOLIP_SPAN_ALL = 1     /* everything labelled */
} emolip_span;

/* Settings of an evaluation (emolip_eval_set). */
typedef enum emolip_eval_param {
    EMOLIP_EVAL_SPAN = 201,       /* emolip_span; SPEECH */
    EMOLIP_EVAL_REST = 202,       /* emolip_rest NONE, AUTO, PAUSE or
                                     INTERVAL; AUTO */
    EMOLIP_EVAL_REST_START = 203, /* seconds, >= 0, for REST_INTERVAL; 0 */
    EMOLIP_EVAL_REST_END = 204,   /* seconds, > REST_START; 0 */
    EMOLIP_EVAL_LAG_MAX = 205,    /* lag window, s, 0..10; 0.2 */
    EMOLIP_EVAL_LAG_STEP = 206    /* lag step, s, > 0 and <= 10, at most 1000
                                     steps in the window; 0.005 */
} emolip_eval_param;

/* What one run compared (emolip_eval_info). */
typedef struct emolip_eval_info {
    int64_t samples;        /* measured samples compared */
    double span_start;      /* s */
    double span_end;        /* s: the span, cut at the generated end */
    int32_t span;           /* emolip_span used: ALL when SPEECH found no
                               label but pauses */
    int32_t rest;           /* emolip_rest used: NONE, PAUSE, INTERVAL or
                               CLOSED */
    double rest_start;      /* s: the samples the rest came from; NaN */
    double rest_end;        /*    for NONE (a single sample for CLOSED) */
    int64_t rest_label;     /* the pause label used, or -1 */
    double rest_offset[EMOLIP_NLIPS]; /* mm subtracted; 0 where not measured */
    double duration;        /* s: the end of the last label */
    double fps;             /* the session's */
    int64_t frames;         /* frames generated */
    int64_t nearest;        /* labels the table answered with the nearest
                               viseme, and ... */
    int64_t unknown;        /* ... symbols it does not list (fallbacks) */
} emolip_eval_info;
EMOLIP_API size_t emolip_eval_info_size(void);

/* What emolip_eval_series hands out. */
typedef enum emolip_series {
    EMOLIP_SERIES_TIME = 0,      /* the measured sample times, s (any curve) */
    EMOLIP_SERIES_MEASURED = 1,  /* measured minus the rest offset, mm */
    EMOLIP_SERIES_GENERATED = 2, /* generated at the measured sample times */
    EMOLIP_SERIES_FRAMES = 3     /* generated at the frames, i / fps */
} emolip_series;

/* A new evaluation of recordings labelled for table lang, scored with
 * sessions on db. Keeps db and lang: they must outlive it. An evaluation
 * belongs to one thread at a time. */
EMOLIP_API int emolip_eval_new(emolip_eval **out, const emolip_db *db,
                               const emolip_lang *lang);
EMOLIP_API void emolip_eval_free(emolip_eval *ev);
/* ERR_ARG for an unknown param, ERR_RANGE for a value out of range. */
EMOLIP_API int emolip_eval_set(emolip_eval *ev, int param, double value);
EMOLIP_API int emolip_eval_get(const emolip_eval *ev, int param,
                               double *value);
/* Evaluates one recording (see "A recording" above) with session s, which
 * must be a session on the evaluation's db and lang, configured as wanted
 * (emotion, qualifiers, rate, coarticulation ...; fps: curves are made at
 * the session's frame rate and interpolated linearly, so use a high one,
 * 1000 for curves sampled at 500 Hz). s is reset before and after, its
 * settings kept; borrowed for the call. Then: the rest offset of the
 * measured curves, the span, and per curve measured (LO where ULH and LLH
 * are) its score. Errors as for emolip_dbbuild_add; the session's own
 * failures with its text; ERR_RANGE when fewer than 2 samples fall in the
 * span; ERR_LIMIT for more than 20 000 000 frames (lower the session's fps);
 * the text is emolip_eval_last_error. A failed run leaves the
 * previous results and the summary as they were. */
EMOLIP_API int emolip_eval_run(emolip_eval *ev, emolip_session *s,
                               const double *time, size_t n,
                               const double *const lip[EMOLIP_NLIPS],
                               const emolip_phoneme *labels, size_t nlabels);
/* The last run's score of curve (0..6, EMOLIP_CURVE_LO): ERR_STATE before
 * a run, ERR_RANGE for another number, ERR_NOT_FOUND for a curve the
 * recording did not measure. */
EMOLIP_API int emolip_eval_score(const emolip_eval *ev, int curve,
                                 emolip_score *out);
/* The summary of curve over the runs since emolip_eval_new or
 * emolip_eval_reset: n and recordings summed; r, RMSE, bias, the means,
 * lag and lag_r averaged over the recordings (r, lag and lag_r over those
 * where they are defined); the ranges over all. ERR_NOT_FOUND when no run
 * measured the curve. */
EMOLIP_API int emolip_eval_summary(const emolip_eval *ev, int curve,
                                   emolip_score *out);
/* Forgets the summary (the last run's results stay). */
EMOLIP_API int emolip_eval_reset(emolip_eval *ev);
/* What the last run compared. ERR_STATE before a run. */
EMOLIP_API int emolip_eval_info_get(const emolip_eval *ev,
                                    emolip_eval_info *out);
/* Copies series (emolip_series) of curve of the last run into out[0 ..
 * min(cap, count) - 1]; *count (required) is its length: the measured
 * samples (every sample, not only the span's), or the frames. cap 0 (out
 * may be NULL) sizes it. ERR_NOT_FOUND for a curve not measured; TIME and
 * FRAMES need a measured curve too. */
EMOLIP_API int emolip_eval_series(const emolip_eval *ev, int series,
                                  int curve, double *out, size_t cap,
                                  size_t *count);
/* The last error, and the last warning of a run (the first symbol that fell
 * back to another viseme), or "". Owned by the evaluation, valid until the
 * next call on it. */
EMOLIP_API const char *emolip_eval_last_error(const emolip_eval *ev);
EMOLIP_API const char *emolip_eval_last_warning(const emolip_eval *ev);

/* ------------------------------------------------------------------------ */
/* The settings table                                                       */
/* ------------------------------------------------------------------------ */

/* Every parameter of emolip_session_set, emolip_dbbuild_set and
 * emolip_eval_set described as data (as zstd's ZSTD_cParam_getBounds does),
 * so that programs and bindings read names, ranges, defaults and the names
 * of values here instead of repeating them. Static data: any thread. */

/* What a parameter takes (flags). */
enum {
    EMOLIP_PARAM_FLAG_INTEGER = 1,  /* whole numbers only */
    EMOLIP_PARAM_FLAG_SWITCH = 2,   /* 0 (off) or 1 (on) */
    EMOLIP_PARAM_FLAG_CHANGES = 4,  /* a session setting that may change
                                       between pushes */
    EMOLIP_PARAM_FLAG_NAMED = 8,    /* an enumeration: every value is named */
    EMOLIP_PARAM_FLAG_FROM_DB = 16, /* its default is the database's
                                       (default_value is NaN) */
    EMOLIP_PARAM_FLAG_ABOVE_MIN = 32 /* min itself is excluded */
};

typedef struct emolip_param_info {
    int32_t param;        /* EMOLIP_PARAM_*, EMOLIP_BUILD_* or EMOLIP_EVAL_* */
    int32_t flags;        /* EMOLIP_PARAM_FLAG_* */
    double min, max;      /* the range of numbers it takes, inclusive */
    double default_value; /* what a new session, builder or evaluation has */
    int32_t nnames;       /* named values (levels, "auto" ...): indexes 0 ..
                             nnames-1 of emolip_param_value_name */
    int32_t naliases;     /* other spellings of them, indexes nnames ..
                             nnames+naliases-1 ("medium" for tension) */
    char name[32];        /* "fps", "tension", "lag-max" ... (the command
                             line's option names; a builder's and an
                             evaluation's "rest" share one name) */
    char unit[16];        /* "s", "mm", "1/s", or "" */
} emolip_param_info;

EMOLIP_API size_t emolip_param_info_size(void);
/* The description of param: EMOLIP_OK, or ERR_ARG for an unknown param or a
 * NULL out. */
EMOLIP_API int emolip_param_info_get(int param, emolip_param_info *out);
/* Every parameter in turn: index 0, 1 ... until ERR_RANGE (sessions', then
 * the builder's, then the evaluation's, each in enum order). */
EMOLIP_API int emolip_param_info_at(int index, emolip_param_info *out);
/* Named value index of param: its name (static), and its value in *value
 * (may be NULL); NULL past the last. A named value may lie outside min ..
 * max: rate "auto" is 0, lead "auto" is -1. */
EMOLIP_API const char *emolip_param_value_name(int param, int index, double *value);
/* Reads a value of param from text: a name or alias in any ASCII case
 * ("Strong", "medium", "auto", "on"), else a decimal number ("." whatever the
 * locale) in range. ERR_ARG for an unknown param or NULL argument,
 * ERR_NOT_FOUND for text that is neither a name nor a number, ERR_RANGE for
 * a number the parameter does not take. */
EMOLIP_API int emolip_param_parse(int param, const char *text, double *value);
/* EMOLIP_OK when param takes value (a named value, or a number in range,
 * whole if it must be), ERR_RANGE otherwise, ERR_ARG for an unknown param.
 * The setters accept exactly these values (besides, a rest interval must
 * end after it starts, and an evaluation's lag window hold at most 1000
 * steps each way). */
EMOLIP_API int emolip_param_check(int param, double value);

/* ------------------------------------------------------------------------ */
/* Settings that change while the agent speaks                              */
/* ------------------------------------------------------------------------ */

/* The emotion (EMOLIP_PARAM_EMOTION or emolip_session_set_emotion), the
 * tension, the articulation and the rate override may change between two
 * pushes, as an agent's emotion changes within a sentence. A change applies
 * from the next pushed phoneme on: the settings in force move from the old
 * values to the new ones over EMOLIP_PARAM_TRANSITION seconds from that
 * phoneme's start (3x^2 - 2x^3 of the elapsed fraction x; with 0, at once).
 * Every target point takes the blend in force at its own time, so the
 * coarticulation, the speech rate and the curves work on one consistent
 * sequence of targets (docs/MODEL.md, section 10). Nothing before the
 * phoneme changes: frames already released stay as they are, and the
 * frames are a function of the interleaved sequence of setting changes and
 * phonemes alone, whatever the blocks they were pushed in and however the
 * frames are pulled. Settings given between two pushes make one change; a
 * change takes the transition in force when the next phoneme is pushed.
 * With constant settings the frames are those of earlier versions. */

/* EMOLIP_PARAM_TRANSITION: its default and its largest value, in seconds. */
#define EMOLIP_DEFAULT_TRANSITION_S 0.25
#define EMOLIP_MAX_TRANSITION_S 10.0

/* The settings a phoneme's targets used, beside its emolip_phoneme_info.
 * Inside a transition each target point takes the blend at its own time;
 * the blend reported is the one at the middle of the phoneme. */
typedef struct emolip_phoneme_settings {
    int64_t index;   /* the phoneme, push order (as in emolip_phoneme_info) */
    int64_t change;  /* number of the change it was pushed under: 0 for the
                        settings at the start of the utterance, then 1, 2 ...
                        (EMOLIP_COUNT_CHANGES) */
    double emotion[EMOLIP_NEMOTIONS][EMOLIP_NLIPS]; /* the emotion matrix in
                        force, rows the recorded emotions, columns the lips */
    double tension;       /* in force, -1 .. 1 */
    double articulation;  /* in force, -1 .. 1 */
    double rate;          /* EMOLIP_PARAM_RATE given for the phoneme */
    double ratio;         /* the duration ratio (actual / reference) the
                             speech rate used: the blend of the ratios the
                             settings give */
    double weight;        /* share of the settings given for this phoneme in
                             the blend: 1 once their transition is complete */
} emolip_phoneme_settings;

EMOLIP_API size_t emolip_phoneme_settings_size(void);

/* emolip_session_pull_info, and what the phoneme's targets used into
 * *settings (may be NULL). Both pull from one queue: an info pulled with
 * either function is not handed out again. A function of its own, so that
 * emolip_session_pull_info and emolip_phoneme_info stay as they were. */
EMOLIP_API int emolip_session_pull_info_v2(emolip_session *s,
                                           emolip_phoneme_info *out,
                                           emolip_phoneme_settings *settings);

/* ------------------------------------------------------------------------ */
/* Phoneme files                                                            */
/* ------------------------------------------------------------------------ */

/* The phoneme files that aligners, synthesisers and annotation tools write,
 * read into phonemes with start times and durations: one reader for C, the
 * command line, Python and Rust. Formats by name (emolip_phonemes_format_name
 * lists them): "segs" (Festival segments and every xlabel file), "lab" (HTK
 * and MOCHA labels), "timit" (.phn/.wrd, sample numbers), "mlf" (HTK master
 * label files), "hts" (full-context labels), "pho" (MBROLA), "textgrid"
 * (Praat: long, short, chronological and binary), "partitur" (BAS),
 * "tsv", "json" (emolip's own) and "gentle" (Gentle's alignment JSON).
 * Times are resolved to 100 ns ticks, so that every format describing one
 * segmentation gives the same durations bit for bit. A silence that a
 * file marks by a gap or an empty label is a phoneme with the empty symbol
 * "": a session pushes the language table's pause symbol for it.
 *
 * A read result is immutable: any thread may read it; free it once. */
typedef struct emolip_phonemes emolip_phonemes;

/* Reads len bytes of text (borrowed for the call; need not end in a NUL;
 * UTF-8 with or without a BOM, or UTF-16 with a BOM, or binary for Praat's
 * binary TextGrid). format names the format (any case; also the aliases
 * festival, xlabel, htk, mocha, mbrola, praat, bas, par, phn), "auto" to
 * tell it from the contents, or NULL: from the extension of the "source"
 * option if it has a known one, else from the contents. options (may be
 * NULL) is a NULL-terminated list of name/value pairs:
 *   "source"      the name in messages ("<text>"), and its extension;
 *   "tier"        the TextGrid or Partitur tier of the phones (a name, or
 *                 a TextGrid tier's place from 1);
 *   "speaker"     the speaker of a multi-speaker TextGrid ("S1 - phones");
 *   "utterance"   the utterance of an HTK master label file;
 *   "time_unit"   the unit of the times of lab, timit, mlf and hts files:
 *                 "s", "ms", "100ns" (also "htk"), or a sample rate such as
 *                 "16000" or "16kHz".
 * Unknown option names are ERR_ARG. On success *out holds the phonemes
 * (at least one); on failure *out is NULL and err (errcap bytes, may be
 * NULL) holds "source:line: message", perhaps followed by a line
 * "hint: ..." naming the format the text looks like. Statuses: ERR_ARG,
 * ERR_NOMEM, ERR_PARSE (malformed or not phonemes), ERR_NOT_FOUND (no tier,
 * speaker or utterance of that name: the message lists those there are),
 * ERR_LIMIT (the file limit, or a phoneme over 60 s). Any thread. */
EMOLIP_API int emolip_phonemes_read(emolip_phonemes **out, const char *text, size_t len,
                                    const char *format, const char *const *options,
                                    char *err, size_t errcap);
EMOLIP_API void emolip_phonemes_free(emolip_phonemes *phonemes);
/* The name of the k-th format (from 0), NULL past the last. */
EMOLIP_API const char *emolip_phonemes_format_name(size_t k);
/* The format a name or alias stands for (any case), as
 * emolip_phonemes_format_name spells it, or NULL for none. */
EMOLIP_API const char *emolip_phonemes_format_find(const char *name);
/* What a text looks like: a format name, or one of "fap", "emolip-data",
 * "curves", "wav", "binary", "empty" for texts that are not phonemes, or
 * NULL when nothing can be told. The text is borrowed for the call. */
EMOLIP_API const char *emolip_phonemes_sniff(const char *text, size_t len);
/* The format that was read, and the tier the phones came from ("" for a
 * format without tiers); owned by the result. */
EMOLIP_API const char *emolip_phonemes_format(const emolip_phonemes *phonemes);
EMOLIP_API const char *emolip_phonemes_tier(const emolip_phonemes *phonemes);
EMOLIP_API size_t emolip_phonemes_count(const emolip_phonemes *phonemes);
/* Phoneme i (from 0; past the end: "", 0, -1): its symbol ("" a silence),
 * start and duration in seconds and in 100 ns ticks, stress
 * (EMOLIP_STRESS_AUTO unless the file says), and the line of the file it
 * came from. */
EMOLIP_API const char *emolip_phonemes_symbol(const emolip_phonemes *phonemes, size_t i);
EMOLIP_API double emolip_phonemes_start(const emolip_phonemes *phonemes, size_t i);
EMOLIP_API double emolip_phonemes_duration(const emolip_phonemes *phonemes, size_t i);
EMOLIP_API int64_t emolip_phonemes_start_ticks(const emolip_phonemes *phonemes, size_t i);
EMOLIP_API int64_t emolip_phonemes_duration_ticks(const emolip_phonemes *phonemes, size_t i);
EMOLIP_API int emolip_phonemes_stress(const emolip_phonemes *phonemes, size_t i);
EMOLIP_API int emolip_phonemes_line(const emolip_phonemes *phonemes, size_t i);
/* The emotion track of phoneme i, where the file has one (TextGrid tiers,
 * TSV columns, JSON fields named emotion, intensity, tension and
 * articulation): the emotion asked for, or NULL for none, with its
 * intensity (0..1; intensity may be NULL) and the line naming it (line may
 * be NULL); the name is not looked up. emolip_phonemes_level gives the
 * EMOLIP_PARAM_TENSION or EMOLIP_PARAM_ARTICULATION asked for (-1..1), or
 * NaN for none. */
EMOLIP_API const char *emolip_phonemes_emotion(const emolip_phonemes *phonemes, size_t i,
                                               double *intensity, int *line);
EMOLIP_API double emolip_phonemes_level(const emolip_phonemes *phonemes, size_t i,
                                        int param);
/* The warnings of the reading (a guessed tier, a guessed time unit, words
 * left unaligned ...): how many, and the k-th as "source:line: message"
 * (or "source: message"), with its line (0 for the whole file; line may be
 * NULL); NULL past the last. */
EMOLIP_API size_t emolip_phonemes_warning_count(const emolip_phonemes *phonemes);
EMOLIP_API const char *emolip_phonemes_warning(const emolip_phonemes *phonemes, size_t k,
                                               int *line);

/* ------------------------------------------------------------------------ */
/* Output formats                                                           */
/* ------------------------------------------------------------------------ */

typedef enum emolip_format {
    EMOLIP_FORMAT_FAP = 1, /* ASCII MPEG-4 .fap 2.1 */
    EMOLIP_FORMAT_CSV = 2  /* time,ULH,LLH,JAW,LW,UP,LP,LC (s and mm) */
} emolip_format;

/* Writes the header of a file in format into buf (cap bytes, NUL-terminated
 * when it fits). For .fap: "2.1 name fps nframes" (name one token of
 * [A-Za-z0-9._-], fps 1..1000 whole, nframes >= 0). For CSV the header line
 * (name, fps and nframes unused). *len (may be NULL) is the length the text
 * needs without its NUL; ERR_BUFFER if cap <= that length. */
EMOLIP_API int emolip_format_header(int format, const char *name, int fps,
                                    int64_t nframes, char *buf, size_t cap,
                                    size_t *len);
/* Writes one frame as text: for .fap its mask line and its value line, for
 * CSV its row. Same buffer rules as emolip_format_header. A .fap frame with
 * a negative index, a flag other than 0 and 1, or FAP 1 or 2 masked is
 * ERR_ARG; a CSV frame with a time or labial value that is not finite or
 * not below 1e14 in magnitude is ERR_RANGE; on an error buf is "" and *len
 * is 0. */
EMOLIP_API int emolip_format_frame(int format, const emolip_frame *frame,
                                   char *buf, size_t cap, size_t *len);
/* Writes frames[0 .. n-1] (borrowed for the call; may be NULL when n is 0)
 * as emolip_format_frame writes each, one after another, into buf (cap
 * bytes): as many whole frames as fit, never part of one, NUL-terminated
 * when cap > 0 (bytes of buf past the NUL may be written too). The text is
 * the same, byte for byte, as that of the calls one frame at a time; a
 * block costs less (the mask line is made once for a run of frames with
 * the same mask). *len (may be NULL) is the length of the text written,
 * without its NUL; *done (may be NULL) the number of frames it holds.
 * Returns OK when all n are written (ERR_BUFFER for cap 0: not even the
 * NUL fits); ERR_BUFFER when frames[*done] did not fit (write the text out
 * and call again from there; emolip_format_frame with cap 0 tells the
 * length that frame needs); ERR_ARG or ERR_RANGE, as emolip_format_frame,
 * when frames[*done] is refused, the frames before it written. A NULL buf
 * with cap > 0, NULL frames with n > 0 or an unknown format is ERR_ARG with
 * nothing written. Any thread. */
EMOLIP_API int emolip_format_frames(int format, const emolip_frame *frames,
                                    size_t n, char *buf, size_t cap,
                                    size_t *len, size_t *done);

/* ------------------------------------------------------------------------ */
/* Rigs: frames retargeted to the controls of other face rigs               */
/* ------------------------------------------------------------------------ */

/* A rig description (see data/rigs/FORMAT.md) says how the controls of
 * another face rig follow emolip's frames. A continuous rig defines each
 * control (ARKit's jawOpen ...) from the labial parameters and the FAPs:
 * weighted terms, a calibration in mm per unit, clamps and a response
 * curve; applied to a frame it gives one weight per control. A discrete
 * rig defines shapes (visemes, mouth drawings) as points in labial-
 * parameter space; applied to a frame it gives each shape's nearness as a
 * weight (the weights sum to 1), and a cue tracker (emolip_cues) chooses
 * one shape per span of frames: the nearest, with hysteresis and a minimum
 * hold, so that emotion and coarticulation show in the choice.
 *
 * A loaded rig is immutable and may be used from any number of threads at
 * once; a cue tracker belongs to one thread at a time. */

/* Version of the rig description format. */
#define EMOLIP_RIG_FORMAT_VERSION 1

typedef struct emolip_rig emolip_rig;

/* What a rig's controls are. */
typedef enum emolip_rig_kind_id {
    EMOLIP_RIG_CONTINUOUS = 1, /* blend-shape weights, one per control */
    EMOLIP_RIG_DISCRETE = 2    /* shapes: one chosen per span (cues) */
} emolip_rig_kind_id;

/* Loaders, as for the database: on success *out is a new rig (free it with
 * emolip_rig_free); on failure *out is NULL, a negative status is returned
 * and err holds "file:line: message". */
EMOLIP_API int emolip_rig_load(emolip_rig **out, const char *path, char *err,
                               size_t errcap);
EMOLIP_API int emolip_rig_load_mem(emolip_rig **out, const char *data,
                                   size_t len, const char *source_name,
                                   char *err, size_t errcap);
/* Frees a rig. No cue tracker may still use it. NULL is harmless. */
EMOLIP_API void emolip_rig_free(emolip_rig *rig);

/* Introspection. Strings are owned by the rig and live as long as it; they
 * are NULL, and numbers negative (ERR_ARG, ERR_RANGE), for a NULL or
 * out-of-range argument. */
/* The rig's name ("arkit"), its title, and where its names and
 * conventions come from (lines separated by '\n'; "" if the file says
 * nothing). */
EMOLIP_API const char *emolip_rig_name(const emolip_rig *rig);
EMOLIP_API const char *emolip_rig_title(const emolip_rig *rig);
EMOLIP_API const char *emolip_rig_source(const emolip_rig *rig);
/* EMOLIP_RIG_CONTINUOUS or EMOLIP_RIG_DISCRETE. */
EMOLIP_API int emolip_rig_kind(const emolip_rig *rig);
/* Controls (for a discrete rig: its shapes, less the hidden ones) are
 * numbered 0 .. count-1 in file order; every weight array follows it. */
EMOLIP_API int emolip_rig_control_count(const emolip_rig *rig);
EMOLIP_API const char *emolip_rig_control_name(const emolip_rig *rig,
                                               int control);
/* The control's number, or EMOLIP_ERR_NOT_FOUND. Names are case-sensitive. */
EMOLIP_API int emolip_rig_control_find(const emolip_rig *rig, const char *name);
/* A shape's id (its id= in the file, such as a viseme number; by default
 * its control number); a continuous control's number. */
EMOLIP_API int emolip_rig_control_id(const emolip_rig *rig, int control);
/* 1 if the control can move (a continuous control with terms; every
 * shape), 0 if it always holds one value (an undriven control). */
EMOLIP_API int emolip_rig_control_driven(const emolip_rig *rig, int control);
/* A discrete rig's rest shape (the closed mouth between utterances: its
 * 'rest' line, else the shape nearest the rest position), as a control
 * number; EMOLIP_ERR_ARG for a continuous rig. */
EMOLIP_API int emolip_rig_rest(const emolip_rig *rig);

/* Applies the rig to one frame: weights[c] for control c, c < count, with
 * cap >= emolip_rig_control_count(rig) (else ERR_BUFFER). Reads the
 * frame's labial parameters (a non-finite one counts as 0, one beyond 1e6 mm
 * as 1e6) and the FAPs its mask drives. Continuous: each
 * control's value, inside its clamps (0..1 unless the file says else).
 * Discrete: each shape's weight, from 0 to 1, summing to 1 over the shapes
 * (hidden shapes included). Borrows everything; keeps nothing. */
EMOLIP_API int emolip_rig_apply(const emolip_rig *rig, const emolip_frame *frame,
                                double *weights, size_t cap);
/* The same for n frames: weights[i * count + c] for frame i, with
 * cap >= n * count. */
EMOLIP_API int emolip_rig_apply_n(const emolip_rig *rig,
                                  const emolip_frame *frames, size_t n,
                                  double *weights, size_t cap);

/* One span of frames showing one shape of a discrete rig. */
typedef struct emolip_cue {
    double start;    /* seconds: the time of its first frame */
    double end;      /* seconds: the time of the frame after its last one
                        (the next cue's start; for the last cue, its last
                        frame's time plus one frame interval) */
    int64_t frame;   /* index of its first frame */
    int64_t nframes; /* frames it spans, >= 1 */
    int32_t shape;   /* control number of the shape */
    int32_t id;      /* the shape's id (emolip_rig_control_id) */
} emolip_cue;

EMOLIP_API size_t emolip_cue_size(void);

/* A cue tracker: frames of one utterance stream are pushed in, in time
 * order; cues come out with a pull, each as soon as the shape after it has
 * been chosen (and the last one after emolip_cues_finish). Cues wait in
 * the tracker until pulled: pull as you go. */
typedef struct emolip_cues emolip_cues;

/* Creates a tracker on a discrete rig, which it keeps: the rig must
 * outlive it. ERR_ARG for a NULL argument or a continuous rig. */
EMOLIP_API int emolip_cues_new(emolip_cues **out, const emolip_rig *rig);
EMOLIP_API void emolip_cues_free(emolip_cues *cues);
/* Starts a new stream: drops the current span and every cue not pulled. */
EMOLIP_API int emolip_cues_reset(emolip_cues *cues);
/* Pushes n frames. ERR_ARG for a NULL argument (frames may be NULL when n
 * is 0), for a frame whose time is not finite or not later than the
 * previous frame's; ERR_STATE after emolip_cues_finish; nothing of the
 * block is taken when one frame is refused. */
EMOLIP_API int emolip_cues_push(emolip_cues *cues, const emolip_frame *frames,
                                size_t n);
/* Ends the stream: the current span becomes the last cue. */
EMOLIP_API int emolip_cues_finish(emolip_cues *cues);
/* Pulls the next cue into *out: EMOLIP_OK, EMOLIP_AGAIN when none is
 * complete before more frames, EMOLIP_DONE after the last cue of a
 * finished stream. */
EMOLIP_API int emolip_cues_pull(emolip_cues *cues, emolip_cue *out);

#ifdef __cplusplus
}
#endif

#endif /* EMOLIP_H */
