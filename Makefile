# qrhyper - top-level build.
#   make                 static + shared library and the qrhyper CLI (in build/)
#   make check           build and run every test (unit tests + registered extra checks)
#   make demo            run the verification drivers on shipped inputs
#   make install PREFIX=/usr/local
# Extra rules live in *.mk fragments next to what they build (verification/, tests/,
# bench/); each may append to CHECK_TARGETS, DEMO_TARGETS and DEB_PACKAGES.
# Missing Debian packages (DEB_PACKAGES) are installed by `make deps` when run as root.

VERSION_MAJOR := 0
VERSION_MINOR := 3
VERSION_PATCH := 0
VERSION       := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)

CC      ?= cc
FC      ?= gfortran
B       ?= build
PREFIX  ?= /usr/local
OPT     ?= -O2
SAN     ?=
ifeq ($(SAN),1)
  B       := build-san
  SANFLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
endif
CFLAGS  ?= $(OPT) -g
ALL_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Werror -fPIC \
             -Iinclude -Isrc/core -Isrc -Imodels $(SANFLAGS) $(CFLAGS)
LDLIBS  = -llapack -lblas -lm
LDFLAGS += $(SANFLAGS)

# models/*.c (but the registry) are model templates, compiled by src/core/model_instance.c
MODEL_SRC := $(sort $(filter-out models/registry.c,$(wildcard models/*.c)))
LIB_SRC  := $(sort $(filter-out src/core/model_instance.c,$(wildcard src/core/*.c)) \
              $(wildcard src/abaqus/*.c src/fit/*.c src/driver/*.c) models/registry.c)
CLI_SRC  := $(sort $(wildcard src/cli/*.c) $(wildcard verification/*.c))
TEST_SRC := $(sort $(wildcard tests/test_*.c))
TSUP_SRC := $(sort $(wildcard tests/support/*.c))
MODEL_OBJ := $(MODEL_SRC:%.c=$(B)/obj/%.o)
LIB_OBJ  := $(LIB_SRC:%.c=$(B)/obj/%.o) $(MODEL_OBJ)
CLI_OBJ  := $(CLI_SRC:%.c=$(B)/obj/%.o)
TSUP_OBJ := $(TSUP_SRC:%.c=$(B)/obj/%.o)
TESTS    := $(TEST_SRC:tests/%.c=$(B)/tests/%)
DEPS     := $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TSUP_OBJ:.o=.d) $(TESTS:=.d)

STATIC   := $(B)/libqrhyper.a
SONAME   := libqrhyper.so.$(VERSION_MAJOR)
SHARED   := $(B)/libqrhyper.so.$(VERSION_MAJOR).$(VERSION_MINOR)
CLI      := $(B)/qrhyper

DEB_PACKAGES := liblapack-dev libcmocka-dev pkg-config
CHECK_TARGETS :=
DEMO_TARGETS :=
DEMO_OUT ?= demo-out

.PHONY: all lib cli check check-unit demo install deps clean
all: lib cli

-include $(sort $(wildcard src/*.mk verification/*.mk verification/*/*.mk tests/*.mk tests/*/*.mk bench/*.mk))

lib: $(STATIC) $(SHARED)
cli: $(CLI)

$(B)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -MMD -MP -c $< -o $@

# A model file is a scalar template: compiled twice (double, double _Complex) through
# src/core/model_instance.c (qrhyper/model.h).
$(MODEL_OBJ): $(B)/obj/models/%.o: models/%.c src/core/model_instance.c
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -DQRH_MODEL_SOURCE='"$(notdir $<)"' -MMD -MP -MT $@ -c \
	  src/core/model_instance.c -o $@

# The lane instances pass 8-double vectors between always-inline helpers; GCC's note about
# the ABI of such arguments concerns exported functions only (there are none).
$(MODEL_OBJ) $(B)/obj/src/core/block.o: ALL_CFLAGS += -Wno-psabi

$(STATIC): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(SHARED): $(LIB_OBJ) src/libqrhyper.map
	$(CC) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=src/libqrhyper.map \
	  $(LDFLAGS) -o $@ $(LIB_OBJ) $(LDLIBS)
	ln -sf $(notdir $(SHARED)) $(B)/$(SONAME)
	ln -sf $(notdir $(SHARED)) $(B)/libqrhyper.so
	ln -sf $(notdir $(SHARED)) $(B)/libQRHYPER.so

$(CLI): $(CLI_OBJ) $(STATIC)
	$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(STATIC) $(LDLIBS)

$(B)/tests/%: tests/%.c $(TSUP_OBJ) $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Itests/support -MMD -MP $(LDFLAGS) -o $@ $< $(TSUP_OBJ) $(STATIC) \
	  -lcmocka $(LDLIBS) -lpthread

# Unit tests: every tests/test_*.c is one cmocka program.
check-unit: $(TESTS) $(CLI)
	@set -e; for t in $(TESTS); do echo "== $$t"; QRH_CLI=$(CLI) $$t; done

# Under SAN=1 the CalculiX runs are skipped: ccx is not built with ASan and cannot load an
# ASan-instrumented libQRHYPER.so.
ifeq ($(SAN),1)
  CHECK_TARGETS := $(filter-out check-calculix check-fit-ccx check-discover-ccx,$(CHECK_TARGETS))
endif
check: deps all check-unit $(CHECK_TARGETS)
	@echo "make check: all tests passed"
	@echo "check: $(words $(TESTS) $(CHECK_TARGETS)) passed, 0 failed"

demo: deps all $(DEMO_TARGETS)

# Install missing Debian packages when root; otherwise say what is missing.
deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "make deps: installing Debian packages:$$missing"; \
	    (apt-get update -qq || true) && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else echo "make deps: missing Debian packages (run as root or install):$$missing"; exit 1; fi; \
	fi

install: all
	install -d $(DESTDIR)$(PREFIX)/include/qrhyper $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/bin
	install -m 644 include/qrhyper/qrhyper.h $(DESTDIR)$(PREFIX)/include/qrhyper/
	install -m 644 $(STATIC) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(SHARED) $(DESTDIR)$(PREFIX)/lib/
	ln -sf $(notdir $(SHARED)) $(DESTDIR)$(PREFIX)/lib/$(SONAME)
	ln -sf $(notdir $(SHARED)) $(DESTDIR)$(PREFIX)/lib/libqrhyper.so
	ln -sf $(notdir $(SHARED)) $(DESTDIR)$(PREFIX)/lib/libQRHYPER.so
	install -m 755 $(CLI) $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' src/qrhyper.pc.in \
	  > $(DESTDIR)$(PREFIX)/lib/pkgconfig/qrhyper.pc

clean:
	rm -rf build build-san

-include $(DEPS)
